// vertex_ring_faces: for each face, the other faces that share at least one vertex with it.
//
// Input:  F (m x 3), vertex_count the number of vertices.
// Output: CSR arrays; the neighbours of face f are index[start[f] .. start[f + 1]), each
//         listed once, in increasing order.
#pragma once
#include <vector>

#include "triangle_mesh.h"

namespace sspq {

struct VertexRing {
  std::vector<int> start, index;
};

VertexRing vertex_ring_faces(const Faces& F, int vertex_count);

}  // namespace sspq
