#include "polygon_planes.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <sstream>

#include "mesh_error.h"

namespace sspq {

Eigen::Vector3d best_fit_normal(const Eigen::Ref<const Vectors3>& centred,
                                const Eigen::Vector3d& orientation) {
  const Eigen::Matrix3d covariance = centred.transpose() * centred;
  // Eigenvalues come in increasing order: the first vector is the plane normal. The
  // iterative solver, because computeDirect loses accuracy when two eigenvalues are close to
  // zero relative to the largest (long thin panels).
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
  Eigen::Vector3d normal = eigen.eigenvectors().col(0);
  if (normal.dot(orientation) < 0) normal = -normal;
  return normal;
}

bool polygon_crosses_itself(const Eigen::Ref<const Vectors3>& P, const Eigen::Vector3d& normal) {
  const Eigen::Vector3d e1 = normal.unitOrthogonal(), e2 = normal.cross(e1);
  const int k = static_cast<int>(P.rows());
  Eigen::Matrix<double, Eigen::Dynamic, 2> Q(k, 2);
  Q.col(0) = P * e1;
  Q.col(1) = P * e2;
  auto side = [&](int a, int b, int c) {
    const Eigen::RowVector2d u = Q.row(b) - Q.row(a), w = Q.row(c) - Q.row(a);
    return u(0) * w(1) - u(1) * w(0);
  };
  for (int i = 0; i < k; ++i)
    for (int j = i + 2; j < k; ++j) {
      if (i == 0 && j == k - 1) continue;  // neighbours through corner 0
      const int i1 = (i + 1) % k, j1 = (j + 1) % k;
      if (side(i, i1, j) * side(i, i1, j1) <= 0 && side(j, j1, i) * side(j, j1, i1) <= 0)
        return true;
    }
  return false;
}

PolygonPlanes polygon_planes(const PolygonMesh& mesh) {
  const int m = mesh.face_count();
  PolygonPlanes planes{Vectors3(m, 3), Vectors3(m, 3), Scalars(m)};
  int first_degenerate = m;
#pragma omp parallel for schedule(static) reduction(min : first_degenerate)
  for (int f = 0; f < m; ++f) {
    const int k = mesh.corner_count(f);
    Vectors3 P(k, 3);
    for (int c = 0; c < k; ++c) P.row(c) = mesh.V.row(mesh.index[mesh.start[f] + c]);
    const Eigen::RowVector3d centroid = P.colwise().mean();
    P.rowwise() -= centroid;
    Eigen::Vector3d area = Eigen::Vector3d::Zero();
    for (int c = 0; c < k; ++c)
      area += 0.5 * P.row(c).transpose().cross(P.row((c + 1) % k).transpose());
    if (area.norm() <= 1e-12 * P.rowwise().squaredNorm().maxCoeff()) {
      first_degenerate = std::min(first_degenerate, f);
      continue;
    }
    const Eigen::Vector3d normal = best_fit_normal(P, area);
    planes.centroid.row(f) = centroid;
    planes.normal.row(f) = normal.transpose();
    planes.deviation(f) = (P * normal).cwiseAbs().maxCoeff();
  }
  if (first_degenerate < m) {
    std::ostringstream s;
    s << "face " << first_degenerate << " is degenerate: its corners are collinear or "
      << "coincide, so it has no plane";
    throw InvalidMeshError(s.str());
  }
  return planes;
}

}  // namespace sspq
