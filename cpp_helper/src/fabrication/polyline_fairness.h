// polyline_fairness: the sparse operator D whose rows are the second differences of a vertex
// function along the mesh polylines; |D x|^2 is the fairness energy of x.
//
// Input:  the polygon_vertex_rings of a mesh with n vertices.
// Output: D (r x n), one row per stencil: at an interior vertex of even valence 2k, the k
//         second differences x_a - 2 x_v + x_b over opposite ring neighbours a, b (a
//         regular quad vertex: its two parameter lines); at an interior vertex of odd
//         valence the umbrella Laplacian x_v - mean of the ring; at a boundary vertex the
//         second difference along the boundary (its two boundary neighbours). Dimensionless
//         coefficients, so |D x|^2 has the squared unit of x.
#pragma once
#include <Eigen/SparseCore>

#include "polygon_vertex_rings.h"

namespace sspq {

Eigen::SparseMatrix<double> polyline_fairness(const VertexRings& rings);

}  // namespace sspq
