// quad_mesh_measures: the paper's scale-free measures of a quad mesh (Sec. 4.2).
//
// Input:  a PolygonMesh that passed check_polygon_mesh, and its polygon_vertex_rings.
// Output: gamma (Eq. 9), the mean over the quads (faces with four corners; others are
//         skipped) of V / A^(3/2), V the volume of the tetrahedron of the four corners, A the
//         quad's area, |(d1 x d2)| / 2 for its diagonals d1, d2 (dimensionless; 0 when planar);
//         phi (Eq. 8), (1 / 2n) sum over the n regular vertices of |pi - alpha| + |pi - beta|
//         in radians (0 when every parameter line runs straight through). A regular vertex is
//         an interior vertex of valence 4; alpha is the angle between its edges to ring
//         neighbours 0 and 2, beta between 1 and 3: going round the vertex through its four
//         faces, an edge is continued by the edge two steps on. NaN where there are no quads
//         or no regular vertices; the counts say how many entered each mean.
#pragma once
#include "polygon_mesh.h"
#include "polygon_vertex_rings.h"

namespace sspq {

struct QuadMeshMeasures {
  double gamma = 0, phi = 0;
  int quad_count = 0, regular_vertex_count = 0;
};

QuadMeshMeasures quad_mesh_measures(const PolygonMesh& mesh, const VertexRings& rings);

}  // namespace sspq
