// validate_mesh: every check a triangle mesh must pass before a pipeline stage uses it.
//
// Input:  V (n x 3, finite), F (m x 3, indices into V).
// Output: the mesh's edge topology (see edge_topology.h), so that callers need not build it
//         twice.
// Throws InvalidMeshError naming the first offending vertex or face: an empty mesh, a NaN
// or infinite coordinate, an index out of range, a face using a vertex twice, a degenerate
// face (its three corners collinear to round-off: twice its area below 1e-12 of the
// squared longest edge), the topological errors of edge_topology, and a non-manifold vertex
// (a "bowtie": its faces form two or more fans that meet only at the vertex, so that no
// disc around it lies in the surface; the message lists the fans' faces). Faces are named
// by their ids (edge_topology.h: the user's polygons of a triangulated mesh).
#pragma once
#include "edge_topology.h"
#include "triangle_mesh.h"

namespace sspq {

EdgeTopology validate_mesh(const Vertices& V, const Faces& F, const FaceIds& ids = {});

}  // namespace sspq
