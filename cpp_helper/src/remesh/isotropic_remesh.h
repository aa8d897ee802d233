// isotropic_remesh: a triangle mesh remeshed to nearly equilateral triangles of a target
// edge length (CGAL's isotropic remeshing, Botsch & Kobbelt 2004: split, collapse, flip,
// tangential relaxation, projection onto the input), for inputs that are too coarse or too
// badly shaped (slivers, needles) for the direction field and the parameterisation.
//
// Input:  V (n x 3), F (m x 3), checked by validate_mesh (length unit L, FreeCAD: mm);
//         target_edge_length (L, > 0); iterations (>= 1).
// Output: the new (V, F), counter-clockwise like the input, and per new face the input
//         face nearest its centroid (origin_face), to carry per-face data over. Interior
//         vertices are projected onto the input surface; the boundary is first split to the
//         target length and then kept (its edges are neither split nor collapsed again), so
//         every boundary vertex lies on the input's boundary polyline and every input
//         boundary vertex is kept.
// Throws InvalidMeshError for a bad mesh or parameter, or a target so small that the
// result would exceed max_faces.
#pragma once
#include "triangle_mesh.h"

namespace sspq {

struct IsotropicRemesh {
  Vertices V;
  Faces F;
  Eigen::VectorXi origin_face;
};

IsotropicRemesh isotropic_remesh(const Vertices& V, const Faces& F, double target_edge_length,
                              int iterations, long long max_faces);

}  // namespace sspq
