// Closed and open test surfaces for the field tests, with their exact principal curvatures.
#pragma once
#include <Eigen/Geometry>
#include <cmath>

#include "principal_curvature.h"
#include "test_meshes.h"

namespace sspq::test {

// Torus ((R + r cos v) cos u, (R + r cos v) sin u, r sin v) on an nu x nv periodic grid,
// outward normals; optionally with every vertex moved by up to `jitter` of a cell in u, v.
inline Mesh torus(int nu, int nv, double R, double r, double jitter = 0.0) {
  const double pi = std::acos(-1.0);
  Mesh m{Vertices(nu * nv, 3), Faces(2 * nu * nv, 3)};
  auto id = [&](int i, int j) { return ((j + nv) % nv) * nu + (i + nu) % nu; };
  unsigned state = 12345u;
  auto noise = [&] {  // deterministic, in [-1, 1)
    state = state * 1103515245u + 12345u;
    return ((state >> 8) & 0xffff) / 32768.0 - 1.0;
  };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const double u = 2 * pi * (i + jitter * noise()) / nu;
      const double v = 2 * pi * (j + jitter * noise()) / nv;
      m.V.row(id(i, j)) << (R + r * std::cos(v)) * std::cos(u),
          (R + r * std::cos(v)) * std::sin(u), r * std::sin(v);
    }
  int f = 0;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      m.F.row(f++) << a, b, c;
      m.F.row(f++) << a, c, d;
    }
  return m;
}

// Exact principal curvatures of that torus at the face centroids (projected to the faces):
// k = cos v / (R + r cos v) along the parallels, 1 / r along the meridians.
inline PrincipalCurvature torus_curvature(const Mesh& m, double R, double r) {
  PrincipalCurvature c(m.F.rows());
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d p =
        (m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))).transpose() / 3.0;
    const Eigen::Vector3d a = m.V.row(m.F(f, 1)) - m.V.row(m.F(f, 0));
    const Eigen::Vector3d b = m.V.row(m.F(f, 2)) - m.V.row(m.F(f, 0));
    const Eigen::Vector3d n = a.cross(b).normalized();
    const double u = std::atan2(p.y(), p.x());
    const double v = std::atan2(p.z(), std::hypot(p.x(), p.y()) - R);
    Eigen::Vector3d parallel(-std::sin(u), std::cos(u), 0.0);
    parallel = (parallel - parallel.dot(n) * n).normalized();
    const Eigen::Vector3d meridian = n.cross(parallel);
    c.k1(f) = std::cos(v) / (R + r * std::cos(v));
    c.k2(f) = 1.0 / r;
    c.d1.row(f) = parallel;
    c.d2.row(f) = meridian;
  }
  return c;
}

// Open cylinder of radius r, axis z, angle span `turn` (radians) and height h, on an
// nu x nv grid; normals away from the axis.
inline Mesh cylinder(int nu, int nv, double r, double turn, double h) {
  return grid_surface(nu, nv, [&](double s, double t) {
    return Eigen::Vector3d(r * std::cos(turn * s), r * std::sin(turn * s), h * t);
  });
}

}  // namespace sspq::test
