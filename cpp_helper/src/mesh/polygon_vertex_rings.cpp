#include "polygon_vertex_rings.h"

#include <sstream>

#include "mesh_error.h"

namespace sspq {

namespace {

// The corners of a face as (vertex, next vertex, previous vertex, face), grouped by vertex.
struct Corner {
  int next, prev, face;
};

}  // namespace

VertexRings polygon_vertex_rings(const PolygonMesh& mesh) {
  const int n = static_cast<int>(mesh.V.rows());
  std::vector<int> corner_start(n + 1, 0);
  for (int i : mesh.index) ++corner_start[i + 1];
  for (int v = 0; v < n; ++v) corner_start[v + 1] += corner_start[v];
  std::vector<Corner> corners(mesh.index.size());
  std::vector<int> fill(corner_start.begin(), corner_start.end() - 1);
  for (int f = 0; f < mesh.face_count(); ++f) {
    const int k = mesh.corner_count(f);
    for (int c = 0; c < k; ++c) {
      const int v = mesh.index[mesh.start[f] + c];
      corners[fill[v]++] = {mesh.index[mesh.start[f] + (c + 1) % k],
                            mesh.index[mesh.start[f] + (c + k - 1) % k], f};
    }
  }

  VertexRings rings;
  rings.start.assign(n + 1, 0);
  rings.on_boundary.assign(n, 0);
  std::vector<char> visited;
  for (int v = 0; v < n; ++v) {
    const int first = corner_start[v], count = corner_start[v + 1] - first;
    if (count == 0) {
      std::ostringstream s;
      s << "vertex " << v << " is used by no face; remove unreferenced vertices first";
      throw InvalidMeshError(s.str());
    }
    // The corner at v whose face lies across the edge (prev, v) has next == prev.
    auto across_prev = [&](int c) {
      int found = -1;
      for (int d = first; d < first + count; ++d)
        if (corners[d].next == corners[c].prev) found = d;
      return found;
    };
    for (int c = first; c < first + count; ++c)
      for (int d = first; d < c; ++d)
        if (corners[c].next == corners[d].next || corners[c].prev == corners[d].prev) {
          const bool out = corners[c].next == corners[d].next;
          std::ostringstream s;
          s << "faces " << corners[d].face << " and " << corners[c].face
            << " both run along the edge from vertex " << (out ? v : corners[c].prev)
            << " to vertex " << (out ? corners[c].next : v)
            << " in the same direction: a non-manifold edge or inconsistent orientation";
          throw InvalidMeshError(s.str());
        }
    // A boundary fan starts at the corner whose edge (v, next) has no face on its other side.
    int begin = first;
    for (int c = first; c < first + count; ++c) {
      bool has_twin = false;
      for (int d = first; d < first + count; ++d) has_twin |= corners[d].prev == corners[c].next;
      if (!has_twin) {
        begin = c;
        rings.on_boundary[v] = 1;
        break;
      }
    }
    visited.assign(count, 0);
    if (rings.on_boundary[v]) rings.neighbour.push_back(corners[begin].next);
    int walked = 0;
    for (int c = begin; c >= 0 && !visited[c - first]; c = across_prev(c)) {
      visited[c - first] = 1;
      rings.neighbour.push_back(corners[c].prev);
      ++walked;
    }
    if (walked != count) {
      std::ostringstream s;
      s << "vertex " << v << " joins several separate fans of faces (a non-manifold vertex; "
        << "faces " << corners[first].face << " and others)";
      throw InvalidMeshError(s.str());
    }
    rings.start[v + 1] = static_cast<int>(rings.neighbour.size());
  }
  return rings;
}

}  // namespace sspq
