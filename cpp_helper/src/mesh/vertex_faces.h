// vertex_faces: the faces incident to each vertex, and the vertex ring of a face.
//
// Input:  F (m x 3), vertex_count the number of vertices.
// Output: CSR arrays; the faces around vertex v are index[start[v] .. start[v + 1]), in
//         increasing order. Linear time (counting sort).
#pragma once
#include <vector>

#include "triangle_mesh.h"

namespace sspq {

struct VertexFaces {
  std::vector<int> start, index;

  // Calls visit(g) once for every face g != f that shares at least one vertex with f.
  template <class Visit>
  void for_each_ring_face(const Faces& F, int f, Visit&& visit) const {
    for (int c = 0; c < 3; ++c) {
      const int v = F(f, c);
      for (int k = start[v]; k < start[v + 1]; ++k) {
        const int g = index[k];
        // A face sharing an earlier corner of f was visited in that corner's fan.
        bool seen = g == f;
        for (int e = 0; e < c && !seen; ++e)
          seen = F(g, 0) == F(f, e) || F(g, 1) == F(f, e) || F(g, 2) == F(f, e);
        if (!seen) visit(g);
      }
    }
  }
};

VertexFaces vertex_faces(const Faces& F, int vertex_count);

}  // namespace sspq
