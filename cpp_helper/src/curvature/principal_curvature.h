// Per-face principal curvatures and directions, the result of every curvature estimator.
//
// Sign convention (tested on the sphere): the tensor C maps a tangent displacement dr to the
// change of the unit normal dn = C dr. With normals pointing out of a sphere of radius R,
// C = I / R and k1 = k2 = +1/R; a dome with upward normals has positive curvature.
// Order: k1 <= k2 (algebraically); d1, d2 are unit 3D vectors in the face plane with
// d1 x d2 = n. Lengths in model units, curvatures in 1/model unit.
#pragma once
#include <cmath>
#include <cstdint>
#include <vector>

#include "triangle_mesh.h"

namespace sspq {

// Which neighbourhood a face's estimate came from (paper method: boundary fallback).
enum class CurvatureSupport : std::uint8_t {
  edge_neighbours = 0,  // the faces across its edges (the paper's Algorithm 2)
  vertex_ring = 1,      // all faces sharing a vertex (fallback, or the ring method)
  none = 2,             // no usable neighbourhood (isolated face): k1 = k2 = 0
};

struct PrincipalCurvature {
  Scalars k1, k2;
  Vectors3 d1, d2;
  std::vector<CurvatureSupport> support;

  explicit PrincipalCurvature(Eigen::Index m)
      : k1(m), k2(m), d1(m, 3), d2(m, 3), support(static_cast<size_t>(m)) {}

  // Stores the eigen-decomposition of C = [[x1, x2], [x2, x3]] given in the frame (e1, e2).
  void set_from_tensor(Eigen::Index f, double x1, double x2, double x3,
                       const Eigen::Vector3d& e1, const Eigen::Vector3d& e2) {
    const double mean = 0.5 * (x1 + x3), half_gap = std::hypot(0.5 * (x1 - x3), x2);
    const double angle = 0.5 * std::atan2(2.0 * x2, x1 - x3);  // of the k2 eigenvector
    const double c = std::cos(angle), s = std::sin(angle);
    k1(f) = mean - half_gap;
    k2(f) = mean + half_gap;
    d2.row(f) = c * e1 + s * e2;
    d1.row(f) = s * e1 - c * e2;  // orthogonal to d2, with d1 x d2 = e1 x e2 = n
  }
};

}  // namespace sspq
