// Small meshes with known answers for the C++ tests.
#pragma once
#include <cmath>
#include <functional>
#include <map>
#include <utility>

#include "triangle_mesh.h"

namespace sspq::test {

struct Mesh {
  Vertices V;
  Faces F;
};

// Icosahedron subdivided `levels` times and projected onto the sphere of `radius`;
// outward-oriented.
inline Mesh icosphere(int levels, double radius) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> P = {{-1, t, 0}, {1, t, 0},  {-1, -t, 0}, {1, -t, 0},
                                    {0, -1, t}, {0, 1, t},  {0, -1, -t}, {0, 1, -t},
                                    {t, 0, -1}, {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  std::vector<Eigen::Vector3i> T = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      P.push_back(0.5 * (P[a] + P[b]));
      return mid[key] = static_cast<int>(P.size()) - 1;
    };
    std::vector<Eigen::Vector3i> next;
    for (const auto& f : T) {
      const int ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      next.insert(next.end(), {{f[0], ab, ca}, {f[1], bc, ab}, {f[2], ca, bc}, {ab, bc, ca}});
    }
    T.swap(next);
  }
  Mesh m{Vertices(P.size(), 3), Faces(T.size(), 3)};
  for (size_t i = 0; i < P.size(); ++i) m.V.row(i) = radius * P[i].normalized();
  for (size_t i = 0; i < T.size(); ++i) m.F.row(i) = T[i];
  return m;
}

// A (nu + 1) x (nv + 1) grid of points surface(s, t), s, t in [0, 1], split into
// triangles along alternating diagonals, counter-clockwise in (s, t).
inline Mesh grid_surface(int nu, int nv,
                         const std::function<Eigen::Vector3d(double, double)>& surface) {
  Mesh m{Vertices((nu + 1) * (nv + 1), 3), Faces(2 * nu * nv, 3)};
  auto id = [&](int i, int j) { return j * (nu + 1) + i; };
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i)
      m.V.row(id(i, j)) = surface(static_cast<double>(i) / nu, static_cast<double>(j) / nv);
  int f = 0;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if ((i + j) % 2 == 0) {
        m.F.row(f++) << a, b, c;
        m.F.row(f++) << a, c, d;
      } else {
        m.F.row(f++) << a, b, d;
        m.F.row(f++) << b, c, d;
      }
    }
  return m;
}

}  // namespace sspq::test
