// ReferenceSurface: the input triangle surface of a shell, and its boundary polyline, for
// closest-point queries (CGAL AABB trees; queries are thread-safe once built).
//
// Input:  V (n x 3), F (m x 3), checked here by validate_mesh (length unit L, FreeCAD: mm).
// Queries: the closest point (L) of the surface, or of its boundary edges, to a point; the
// face (row of F) that holds the closest point of the surface. closest_point(p, hint): the
// same point, found faster when `hint` is a point of the surface near it (the closest point
// to a nearby p: the tree search starts from the distance to the hint instead of searching
// for a start point first).
// A closed surface has no boundary: closest_boundary_point then returns closest_point.
// Built once, it serves any number of queries and planarisations (the Python binding
// sspq_workbench._sspq.ReferenceTree keeps one across helper calls: building the trees of a
// 200k-triangle surface takes about 0.25 s, as long as a few planariser iterations).
#pragma once
#include <memory>

#include "triangle_mesh.h"

namespace sspq {

class ReferenceSurface {
 public:
  ReferenceSurface(const Vertices& V, const Faces& F);
  ~ReferenceSurface();
  ReferenceSurface(const ReferenceSurface&) = delete;
  ReferenceSurface& operator=(const ReferenceSurface&) = delete;

  Eigen::Vector3d closest_point(const Eigen::Vector3d& p) const;
  Eigen::Vector3d closest_point(const Eigen::Vector3d& p, const Eigen::Vector3d& hint) const;
  Eigen::Vector3d closest_boundary_point(const Eigen::Vector3d& p) const;
  int closest_face(const Eigen::Vector3d& p) const;
  bool has_boundary() const;
  Eigen::Index triangle_count() const;

 private:
  struct Trees;
  std::unique_ptr<Trees> trees_;
};

// Distances (L) from each row of P to the surface, and to its boundary edges (to the surface
// itself when it has none).
Scalars distances_to_surface(const ReferenceSurface& surface, const Vertices& P);
Scalars distances_to_boundary(const ReferenceSurface& surface, const Vertices& P);

}  // namespace sspq
