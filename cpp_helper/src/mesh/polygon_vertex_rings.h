// polygon_vertex_rings: the neighbours of every vertex of a polygon mesh in the order of the
// faces around it, and which vertices are on the boundary.
//
// Input:  a PolygonMesh that passed check_polygon_mesh.
// Output: CSR arrays; the neighbours of vertex v are neighbour[start[v] .. start[v + 1]),
//         ordered by walking across the faces around v (one neighbour per incident edge).
//         On a boundary vertex the walk starts and ends at its two boundary neighbours, so
//         front and back of its ring are the neighbours along the boundary. On an interior
//         vertex of valence 4 the ring entries k and k + 2 continue each other: they are the
//         two edges of one parameter line of a quad mesh.
// Throws InvalidMeshError for an edge used twice in the same direction (non-manifold edge
// or inconsistent orientation), a vertex where several fans of faces meet (non-manifold
// vertex) and a vertex that no face uses; the message names the vertex and faces.
#pragma once
#include <vector>

#include "polygon_mesh.h"

namespace sspq {

struct VertexRings {
  std::vector<int> start, neighbour;
  std::vector<char> on_boundary;

  int valence(int v) const { return start[v + 1] - start[v]; }
};

VertexRings polygon_vertex_rings(const PolygonMesh& mesh);

}  // namespace sspq
