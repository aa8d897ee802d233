#include "curvature_rusinkiewicz.h"

#include <Eigen/Dense>

#include "face_geometry.h"

namespace sspq {

PrincipalCurvature curvature_rusinkiewicz(const Vertices& V, const Faces& F) {
  const Eigen::Index m = F.rows();
  const FaceGeometry g = face_geometry(V, F);

  Vectors3 vertex_normal = Vectors3::Zero(V.rows(), 3);
  for (Eigen::Index f = 0; f < m; ++f)
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d p = V.row(F(f, c));
      const Eigen::Vector3d a = V.row(F(f, (c + 1) % 3)).transpose() - p;
      const Eigen::Vector3d b = V.row(F(f, (c + 2) % 3)).transpose() - p;
      vertex_normal.row(F(f, c)) += a.cross(b) / (a.squaredNorm() * b.squaredNorm());
    }
  vertex_normal.rowwise().normalize();

  PrincipalCurvature result(m);
#pragma omp parallel for schedule(static)
  for (Eigen::Index f = 0; f < m; ++f) {
    const Eigen::Vector3d e1 = g.e1.row(f), e2 = g.e2.row(f);
    Eigen::Matrix<double, 6, 3> A = Eigen::Matrix<double, 6, 3>::Zero();
    Eigen::Matrix<double, 6, 1> rhs;
    for (int c = 0; c < 3; ++c) {
      const int i = F(f, c), j = F(f, (c + 1) % 3);
      const Eigen::Vector3d e = V.row(j) - V.row(i);
      const Eigen::Vector3d dn = vertex_normal.row(j) - vertex_normal.row(i);
      const double a = e.dot(e1), b = e.dot(e2);
      A.row(2 * c) << a, b, 0.0;
      A.row(2 * c + 1) << 0.0, a, b;
      rhs(2 * c) = dn.dot(e1);
      rhs(2 * c + 1) = dn.dot(e2);
    }
    // The three edges of a non-degenerate triangle span the plane: full rank.
    const Eigen::Vector3d x = (A.transpose() * A).inverse() * (A.transpose() * rhs);
    result.set_from_tensor(f, x(0), x(1), x(2), e1, e2);
    result.support[static_cast<size_t>(f)] = CurvatureSupport::edge_neighbours;
  }
  return result;
}

}  // namespace sspq
