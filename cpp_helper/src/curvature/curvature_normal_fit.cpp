#include "curvature_normal_fit.h"

#include <Eigen/Dense>

#include "face_geometry.h"
#include "vertex_faces.h"

namespace sspq {
namespace {

// Normal equations of the symmetric-tensor fit, accumulated neighbour by neighbour.
struct TensorFit {
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();

  void add(double a, double b, double p, double q) {
    // Rows [a b 0] x = p and [0 a b] x = q, x = (C11, C12, C22).
    M(0, 0) += a * a;
    M(0, 1) += a * b;
    M(1, 1) += a * a + b * b;
    M(1, 2) += a * b;
    M(2, 2) += b * b;
    rhs += Eigen::Vector3d(a * p, b * p + a * q, b * q);
  }

  // Solves when the system has full rank relative to its scale.
  bool solve(Eigen::Vector3d& x) {
    M(1, 0) = M(0, 1);
    M(2, 1) = M(1, 2);
    const double scale = M.trace() / 3.0;
    if (!(scale > 0.0) || M.determinant() <= 1e-10 * scale * scale * scale) return false;
    x = M.inverse() * rhs;  // closed form for 3 x 3: several times faster than a factorisation
    return x.allFinite();
  }
};

struct TensorField {
  std::vector<Eigen::Vector3d> x;  // (C11, C12, C22) in each face's frame
  std::vector<CurvatureSupport> support;
};

// One least-squares fit per face with the given observation points P (m x 3).
TensorField fit_tensors(const Faces& F, const FaceGeometry& g, const Vectors3& P, const EdgeTopology& topology,
                        const VertexFaces& around, bool edge_neighbours_first) {
  const Eigen::Index m = P.rows();
  TensorField field{std::vector<Eigen::Vector3d>(static_cast<size_t>(m)),
                    std::vector<CurvatureSupport>(static_cast<size_t>(m))};
#pragma omp parallel for schedule(static)
  for (Eigen::Index f = 0; f < m; ++f) {
    const Eigen::Vector3d Pf = P.row(f), n = g.normal.row(f);
    const Eigen::Vector3d e1 = g.e1.row(f), e2 = g.e2.row(f);
    auto add_neighbour = [&](TensorFit& fit, int i) {
      const Eigen::Vector3d dr = P.row(i).transpose() - Pf;
      const Eigen::Vector3d dn = g.normal.row(i).transpose() - n;
      fit.add(dr.dot(e1), dr.dot(e2), dn.dot(e1), dn.dot(e2));
    };
    Eigen::Vector3d& x = field.x[static_cast<size_t>(f)];
    CurvatureSupport& support = field.support[static_cast<size_t>(f)];
    if (edge_neighbours_first) {
      TensorFit fit;
      int count = 0;
      for (int c = 0; c < 3; ++c)
        if (topology.face_across(f, c) >= 0) {
          add_neighbour(fit, topology.face_across(f, c));
          ++count;
        }
      if (count == 3 && fit.solve(x)) {
        support = CurvatureSupport::edge_neighbours;
        continue;
      }
    }
    TensorFit fit;
    around.for_each_ring_face(F, static_cast<int>(f), [&](int g) { add_neighbour(fit, g); });
    if (fit.solve(x)) {
      support = CurvatureSupport::vertex_ring;
    } else {
      x.setZero();
      support = CurvatureSupport::none;
    }
  }
  return field;
}

// Per face, the point c of the face plane with equal H-distance to the three corners, H the
// face's tensor: 2 (p_j - p_i)^T H c = p_j^T H p_j - p_i^T H p_i for the three edges (i, j)
// (one is redundant; all three keep c independent of the corner order), in the frame
// centred at the centroid, solved in the least-squares sense with a small pull towards the
// centroid so that a singular H (parabolic points) leaves c where the centroid is.
Vectors3 adapted_observation_points(const Vertices& V, const Faces& F, const FaceGeometry& g,
                                    const TensorField& tensors) {
  const Eigen::Index m = F.rows();
  Vectors3 P(m, 3);
#pragma omp parallel for schedule(static)
  for (Eigen::Index f = 0; f < m; ++f) {
    const Eigen::Vector3d& x = tensors.x[static_cast<size_t>(f)];
    Eigen::Matrix2d H;
    H << x(0), x(1), x(1), x(2);
    const Eigen::Vector3d G = g.centroid.row(f), e1 = g.e1.row(f), e2 = g.e2.row(f);
    Eigen::Vector2d p[3];
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d d = V.row(F(f, c)).transpose() - G;
      p[c] = Eigen::Vector2d(d.dot(e1), d.dot(e2));
    }
    Eigen::Matrix2d normal = Eigen::Matrix2d::Zero();
    Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector2d &pi = p[i], &pj = p[(i + 1) % 3];
      const Eigen::Vector2d row = 2.0 * H * (pj - pi);
      normal += row * row.transpose();
      rhs += row * (pj.dot(H * pj) - pi.dot(H * pi));
    }
    const double pull = 1e-3 * normal.trace() + 1e-300;
    const Eigen::Vector2d c = (normal + pull * Eigen::Matrix2d::Identity()).inverse() * rhs;
    P.row(f) = G + c(0) * e1 + c(1) * e2;
  }
  return P;
}

}  // namespace

PrincipalCurvature curvature_normal_fit(const Vertices& V, const Faces& F,
                                        const EdgeTopology& topology, NormalFitMethod method) {
  const FaceGeometry g = face_geometry(V, F);
  const VertexFaces around = vertex_faces(F, static_cast<int>(V.rows()));
  TensorField tensors;
  if (method == NormalFitMethod::paper) {
    tensors = fit_tensors(F, g, g.circumcenter, topology, around, true);
  } else {
    const TensorField first = fit_tensors(F, g, g.centroid, topology, around, false);
    tensors = fit_tensors(F, g, adapted_observation_points(V, F, g, first), topology, around, false);
  }
  PrincipalCurvature result(F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d& x = tensors.x[static_cast<size_t>(f)];
    result.set_from_tensor(f, x(0), x(1), x(2), g.e1.row(f), g.e2.row(f));
    result.support[static_cast<size_t>(f)] = tensors.support[static_cast<size_t>(f)];
  }
  return result;
}

}  // namespace sspq
