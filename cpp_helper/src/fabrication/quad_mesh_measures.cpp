#include "quad_mesh_measures.h"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

namespace sspq {

namespace {

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace

QuadMeshMeasures quad_mesh_measures(const PolygonMesh& mesh, const VertexRings& rings) {
  QuadMeshMeasures measures;
  double gamma_sum = 0;
  for (int f = 0; f < mesh.face_count(); ++f) {
    if (mesh.corner_count(f) != 4) continue;
    const int* q = &mesh.index[mesh.start[f]];
    const Eigen::Vector3d a = mesh.V.row(q[0]), b = mesh.V.row(q[1]), c = mesh.V.row(q[2]),
                          d = mesh.V.row(q[3]);
    const double volume = std::abs((b - a).dot((c - a).cross(d - a))) / 6.0;
    const double area = 0.5 * (c - a).cross(d - b).norm();
    gamma_sum += volume / std::pow(area, 1.5);
    ++measures.quad_count;
  }
  double phi_sum = 0;
  for (int v = 0; v < static_cast<int>(mesh.V.rows()); ++v) {
    if (rings.on_boundary[v] || rings.valence(v) != 4) continue;
    const Eigen::Vector3d p = mesh.V.row(v);
    Eigen::Vector3d e[4];
    for (int k = 0; k < 4; ++k) e[k] = mesh.V.row(rings.neighbour[rings.start[v] + k]).transpose() - p;
    phi_sum += std::abs(M_PI - angle_between(e[0], e[2])) + std::abs(M_PI - angle_between(e[1], e[3]));
    ++measures.regular_vertex_count;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  measures.gamma = measures.quad_count ? gamma_sum / measures.quad_count : nan;
  measures.phi = measures.regular_vertex_count ? phi_sum / (2.0 * measures.regular_vertex_count) : nan;
  return measures;
}

}  // namespace sspq
