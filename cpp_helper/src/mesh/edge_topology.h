// edge_topology: face-face adjacency across edges of a triangle mesh.
//
// Input:  F (m x 3) vertex indices, vertex_count the number of rows of V.
// Output: face_across (m x 3): face_across(f, i) is the face on the other side of the edge
//         from F(f, i) to F(f, (i + 1) % 3), or -1 where that edge is on the boundary.
// Throws InvalidMeshError for a duplicate face (same three vertices), a non-manifold edge
// (more than two faces) or two faces that traverse a shared edge in the same direction
// (inconsistent orientation); the message names the faces and vertices.
// Linear time: half-edges are bucketed by their smaller vertex (counting sort).
#pragma once
#include "triangle_mesh.h"

namespace sspq {

struct EdgeTopology {
  Faces face_across;
  int boundary_edge_count = 0;
  int interior_edge_count = 0;
};

EdgeTopology edge_topology(const Faces& F, int vertex_count);

}  // namespace sspq
