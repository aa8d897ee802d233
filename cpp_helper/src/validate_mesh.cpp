#include "validate_mesh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "mesh_error.h"

namespace sspq {

EdgeTopology validate_mesh(const Vertices& V, const Faces& F) {
  const Eigen::Index n = V.rows(), m = F.rows();
  if (n == 0) throw InvalidMeshError("the mesh has no vertices");
  if (m == 0) throw InvalidMeshError("the mesh has no faces");
  for (Eigen::Index v = 0; v < n; ++v)
    if (!V.row(v).allFinite()) {
      std::ostringstream s;
      s << "vertex " << v << " has a NaN or infinite coordinate";
      throw InvalidMeshError(s.str());
    }
  for (Eigen::Index f = 0; f < m; ++f) {
    for (int c = 0; c < 3; ++c) {
      const int i = F(f, c);
      if (i < 0 || i >= n) {
        std::ostringstream s;
        s << "face " << f << " refers to vertex " << i << ", but the mesh has " << n
          << " vertices (valid indices 0.." << n - 1 << ")";
        throw InvalidMeshError(s.str());
      }
    }
    const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
    if (a == b || b == c || c == a) {
      std::ostringstream s;
      s << "face " << f << " uses a vertex twice (" << a << ", " << b << ", " << c << ")";
      throw InvalidMeshError(s.str());
    }
    const Eigen::Vector3d e0 = V.row(b) - V.row(a), e1 = V.row(c) - V.row(b),
                          e2 = V.row(a) - V.row(c);
    const double longest2 =
        std::max({e0.squaredNorm(), e1.squaredNorm(), e2.squaredNorm()});
    if (!(e0.cross(e1).norm() > 1e-12 * longest2)) {
      std::ostringstream s;
      s << "face " << f << " (vertices " << a << ", " << b << ", " << c
        << ") is degenerate: its corners are collinear or coincide";
      throw InvalidMeshError(s.str());
    }
  }
  return edge_topology(F, static_cast<int>(n));
}

}  // namespace sspq
