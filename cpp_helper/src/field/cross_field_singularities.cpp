#include "cross_field_singularities.h"

#include "vertex_index.h"

namespace sspq {

CrossFieldSingularities cross_field_singularities(const Vertices& V, const Faces& F,
                                                  const EdgeTopology& topology,
                                                  const FaceGeometry& geometry,
                                                  const FaceTransport& transport,
                                                  const VertexFaces& vertex_faces,
                                                  const Scalars& angle) {
  const Eigen::Index n = V.rows();
  std::vector<int> quarter_turns(static_cast<size_t>(n), 0);
  std::vector<char> boundary(static_cast<size_t>(n), 0);
#pragma omp parallel for schedule(static)
  for (Eigen::Index v = 0; v < n; ++v) {
    bool open = false;
    quarter_turns[v] = vertex_index(V, F, topology, geometry, transport, vertex_faces, angle,
                                    static_cast<int>(v), open);
    boundary[v] = open;
  }
  CrossFieldSingularities result;
  for (Eigen::Index v = 0; v < n; ++v)
    if (quarter_turns[v] != 0) {
      result.vertex.push_back(static_cast<int>(v));
      result.quarter_turns.push_back(quarter_turns[v]);
      result.on_boundary.push_back(boundary[v]);
    }
  return result;
}

}  // namespace sspq
