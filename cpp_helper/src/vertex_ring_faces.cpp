#include "vertex_ring_faces.h"

#include <algorithm>

namespace sspq {

VertexRing vertex_ring_faces(const Faces& F, int vertex_count) {
  const int m = static_cast<int>(F.rows());
  // Vertex -> incident faces, CSR.
  std::vector<int> vstart(static_cast<size_t>(vertex_count) + 1, 0);
  for (int f = 0; f < m; ++f)
    for (int c = 0; c < 3; ++c) ++vstart[F(f, c) + 1];
  for (int v = 0; v < vertex_count; ++v) vstart[v + 1] += vstart[v];
  std::vector<int> vfaces(vstart.back()), fill(vstart.begin(), vstart.end() - 1);
  for (int f = 0; f < m; ++f)
    for (int c = 0; c < 3; ++c) vfaces[fill[F(f, c)]++] = f;

  VertexRing ring;
  ring.start.assign(static_cast<size_t>(m) + 1, 0);
  ring.index.reserve(static_cast<size_t>(m) * 12);
  std::vector<int> local;
  for (int f = 0; f < m; ++f) {
    local.clear();
    for (int c = 0; c < 3; ++c) {
      const int v = F(f, c);
      for (int k = vstart[v]; k < vstart[v + 1]; ++k)
        if (vfaces[k] != f) local.push_back(vfaces[k]);
    }
    std::sort(local.begin(), local.end());
    local.erase(std::unique(local.begin(), local.end()), local.end());
    ring.index.insert(ring.index.end(), local.begin(), local.end());
    ring.start[f + 1] = static_cast<int>(ring.index.size());
  }
  return ring;
}

}  // namespace sspq
