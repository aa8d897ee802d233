// polygon_planes: the least-squares (best-fit) plane of every face of a polygon mesh and how
// far its corners are from it: the fabrication planarity of a glass panel.
//
// Input:  a PolygonMesh that passed check_polygon_mesh (length unit L, FreeCAD: mm).
// Output, per face (m rows): the centroid of its corners (L), the unit normal of the plane
//         through the centroid that minimises the sum of squared corner distances, oriented
//         along the face's vector area (counter-clockwise corners), and the deviation: the
//         largest distance of a corner from that plane (L).
// Throws InvalidMeshError for a degenerate face (vector area below 1e-12 of the squared
// longest distance of a corner from the centroid: the corners are collinear).
#pragma once
#include "polygon_mesh.h"

namespace sspq {

struct PolygonPlanes {
  Vectors3 centroid, normal;
  Scalars deviation;
};

PolygonPlanes polygon_planes(const PolygonMesh& mesh);

// The best-fit plane of the k corners P (k x 3, centred on their centroid): unit normal,
// oriented along `orientation` (the vector area). Shared by polygon_planes and the
// planariser's local step.
Eigen::Vector3d best_fit_normal(const Eigen::Ref<const Vectors3>& centred,
                                const Eigen::Vector3d& orientation);

// Whether the polygon P (k x 3), projected along `normal` onto a plane, crosses itself: two
// edges that are not neighbours meet.
bool polygon_crosses_itself(const Eigen::Ref<const Vectors3>& P, const Eigen::Vector3d& normal);

}  // namespace sspq
