#include "vertex_faces.h"

namespace sspq {

VertexFaces vertex_faces(const Faces& F, int vertex_count) {
  const int m = static_cast<int>(F.rows());
  VertexFaces vf;
  vf.start.assign(static_cast<size_t>(vertex_count) + 1, 0);
  for (int f = 0; f < m; ++f)
    for (int c = 0; c < 3; ++c) ++vf.start[F(f, c) + 1];
  for (int v = 0; v < vertex_count; ++v) vf.start[v + 1] += vf.start[v];
  vf.index.resize(static_cast<size_t>(vf.start.back()));
  std::vector<int> fill(vf.start.begin(), vf.start.end() - 1);
  for (int f = 0; f < m; ++f)
    for (int c = 0; c < 3; ++c) vf.index[fill[F(f, c)]++] = f;
  return vf;
}

}  // namespace sspq
