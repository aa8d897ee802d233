#include "validate_mesh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "mesh_error.h"
#include "vertex_faces.h"

namespace sspq {
namespace {

constexpr size_t kListedFaces = 8;  // per fan, in the message

// Throws InvalidMeshError for the first vertex whose faces are not one fan: a fan is what
// turning around the vertex across the edges that contain it reaches from one face.
void check_vertex_fans(const Faces& F, const EdgeTopology& topology, int vertex_count,
                       const FaceIds& ids) {
  const VertexFaces around = vertex_faces(F, vertex_count);
  std::vector<int> reached_at(static_cast<size_t>(F.rows()), -1);  // the vertex last turned about
  std::vector<int> fan;
  // Adds the fan of vertex v through face `first` to `fan`.
  auto turn = [&](int v, int first) {
    reached_at[first] = v;
    fan.push_back(first);
    // Edge c of a face runs from corner c to corner c + 1: from v (forward) and into v
    // (backward, corner c + 2).
    for (int step : {0, 2}) {
      for (int f = first;;) {
        const int c = F(f, 0) == v ? 0 : F(f, 1) == v ? 1 : 2;
        const int g = topology.face_across(f, (c + step) % 3);
        if (g < 0 || reached_at[g] == v) break;
        reached_at[g] = v;
        fan.push_back(g);
        f = g;
      }
    }
  };
  for (int v = 0; v < vertex_count; ++v) {
    const int valence = around.start[v + 1] - around.start[v];
    if (valence == 0) continue;
    fan.clear();
    turn(v, around.index[around.start[v]]);
    if (static_cast<int>(fan.size()) == valence) continue;
    std::vector<std::vector<int>> fans{fan};
    for (int k = around.start[v]; k < around.start[v + 1]; ++k)
      if (reached_at[around.index[k]] != v) {
        fan.clear();
        turn(v, around.index[k]);
        fans.push_back(fan);
      }
    std::ostringstream s;
    s << "non-manifold vertex " << v << ": its faces form " << fans.size()
      << " fans that meet only at this vertex (faces ";
    for (size_t i = 0; i < fans.size(); ++i) {
      for (int& f : fans[i]) f = face_id(ids, f);
      std::sort(fans[i].begin(), fans[i].end());
      fans[i].erase(std::unique(fans[i].begin(), fans[i].end()), fans[i].end());
      s << (i ? "; " : "");
      for (size_t j = 0; j < std::min(fans[i].size(), kListedFaces); ++j)
        s << (j ? ", " : "") << fans[i][j];
      if (fans[i].size() > kListedFaces) s << ", ...";
    }
    s << "); the faces around a vertex must be joined across its edges";
    throw InvalidMeshError(s.str());
  }
}

}  // namespace

EdgeTopology validate_mesh(const Vertices& V, const Faces& F, const FaceIds& ids) {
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
        s << "face " << face_id(ids, static_cast<int>(f)) << " refers to vertex " << i << ", but the mesh has " << n
          << " vertices (valid indices 0.." << n - 1 << ")";
        throw InvalidMeshError(s.str());
      }
    }
    const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
    if (a == b || b == c || c == a) {
      std::ostringstream s;
      s << "face " << face_id(ids, static_cast<int>(f)) << " uses a vertex twice (" << a << ", "
        << b << ", " << c << ")";
      throw InvalidMeshError(s.str());
    }
    // In units of the face's own size, so that neither 1e-84 nor 1e156 under- or overflows.
    Eigen::Vector3d e0 = V.row(b) - V.row(a), e1 = V.row(c) - V.row(b), e2 = V.row(a) - V.row(c);
    const double size = std::max({e0.cwiseAbs().maxCoeff(), e1.cwiseAbs().maxCoeff(),
                                  e2.cwiseAbs().maxCoeff()});
    if (size > 0 && std::isfinite(size)) {
      e0 /= size;
      e1 /= size;
      e2 /= size;
    }
    const double longest2 =
        std::max({e0.squaredNorm(), e1.squaredNorm(), e2.squaredNorm()});
    if (!(size > 0 && std::isfinite(size) && e0.cross(e1).norm() > 1e-12 * longest2)) {
      std::ostringstream s;
      s << "face " << face_id(ids, static_cast<int>(f))
        << (ids.empty() ? " (vertices " : " (its fan triangle of vertices ") << a << ", " << b
        << ", " << c << ") is degenerate: its corners are collinear or coincide";
      throw InvalidMeshError(s.str());
    }
  }
  EdgeTopology topology = edge_topology(F, static_cast<int>(n), ids);
  check_vertex_fans(F, topology, static_cast<int>(n), ids);
  return topology;
}

}  // namespace sspq
