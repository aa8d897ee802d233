#include "curvature_normal_fit.h"

#include <Eigen/Dense>

#include "face_geometry.h"
#include "vertex_ring_faces.h"

namespace sspq {
namespace {

// Normal equations of the symmetric-tensor fit, accumulated neighbour by neighbour.
struct TensorFit {
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();

  void add(double a, double b, double p, double q) {
    // Rows [a b 0] x = p and [0 a b] x = q.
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
    x = M.llt().solve(rhs);
    return x.allFinite();
  }
};

}  // namespace

PrincipalCurvature curvature_normal_fit(const Vertices& V, const Faces& F,
                                        const EdgeTopology& topology,
                                        NormalFitNeighbourhood neighbourhood) {
  const Eigen::Index m = F.rows();
  const FaceGeometry g = face_geometry(V, F);
  const VertexRing ring = vertex_ring_faces(F, static_cast<int>(V.rows()));
  PrincipalCurvature result(m);

#pragma omp parallel for schedule(static)
  for (Eigen::Index f = 0; f < m; ++f) {
    const Eigen::Vector3d O = g.circumcenter.row(f), n = g.normal.row(f);
    const Eigen::Vector3d e1 = g.e1.row(f), e2 = g.e2.row(f);
    auto add_neighbour = [&](TensorFit& fit, int i) {
      const Eigen::Vector3d dr = g.circumcenter.row(i).transpose() - O;
      const Eigen::Vector3d dn = g.normal.row(i).transpose() - n;
      fit.add(dr.dot(e1), dr.dot(e2), dn.dot(e1), dn.dot(e2));
    };
    auto fit_ring = [&](TensorFit& fit) {
      for (int k = ring.start[f]; k < ring.start[f + 1]; ++k) add_neighbour(fit, ring.index[k]);
    };

    Eigen::Vector3d x;
    CurvatureSupport support = CurvatureSupport::vertex_ring;
    bool solved = false;
    if (neighbourhood == NormalFitNeighbourhood::edge_neighbours) {
      TensorFit fit;
      int count = 0;
      for (int c = 0; c < 3; ++c)
        if (topology.face_across(f, c) >= 0) {
          add_neighbour(fit, topology.face_across(f, c));
          ++count;
        }
      solved = count == 3 && fit.solve(x);
      if (solved) support = CurvatureSupport::edge_neighbours;
    }
    if (!solved) {
      TensorFit fit;
      fit_ring(fit);
      solved = fit.solve(x);
    }
    if (!solved) {
      x.setZero();
      support = CurvatureSupport::none;
    }
    result.set_from_tensor(f, x(0), x(1), x(2), e1, e2);
    result.support[static_cast<size_t>(f)] = support;
  }
  return result;
}

}  // namespace sspq
