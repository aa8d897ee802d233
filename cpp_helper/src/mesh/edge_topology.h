// edge_topology: face-face adjacency across edges of a triangle mesh.
//
// Input:  F (m x 3) vertex indices, vertex_count the number of rows of V.
// Output: face_across (m x 3): face_across(f, i) is the face on the other side of the edge
//         from F(f, i) to F(f, (i + 1) % 3), or -1 where that edge is on the boundary.
// Throws InvalidMeshError for a duplicate face (same three vertices), a non-manifold edge
// (more than two faces) or two faces that traverse a shared edge in the same direction
// (inconsistent orientation); the message names the faces (by their ids) and vertices.
// Linear time: half-edges are bucketed by their smaller vertex (counting sort).
#pragma once
#include <vector>

#include "triangle_mesh.h"

namespace sspq {

struct EdgeTopology {
  Faces face_across;
  int boundary_edge_count = 0;
  int interior_edge_count = 0;
};

// The ids that error messages give to the rows of F: empty for the rows themselves; for a
// mesh fan-triangulated from polygons, the polygon (the user's face) of each triangle.
using FaceIds = std::vector<int>;

inline int face_id(const FaceIds& ids, int f) { return ids.empty() ? f : ids[f]; }

EdgeTopology edge_topology(const Faces& F, int vertex_count, const FaceIds& ids = {});

}  // namespace sspq
