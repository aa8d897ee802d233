// vertex_index: the index of a cross field at one vertex, in quarter turns (the conventions
// are cross_field_singularities').
//
// Input:  the mesh, its topology, geometry, transport and vertex faces, the cross angle per
//         face, and the vertex v.
// Output: the index of v times 4 (0 for a vertex no face uses); on_boundary is set when a
//   fan of faces around v is open. Walks each fan around v once: K + sum of delta for a
//   closed fan, k_g + sum of delta + psi_out - psi_in for an open one, summed over the fans
//   and rounded to quarter turns.
#pragma once
#include "edge_topology.h"
#include "face_geometry.h"
#include "face_transport.h"
#include "triangle_mesh.h"
#include "vertex_faces.h"

namespace sspq {

int vertex_index(const Vertices& V, const Faces& F, const EdgeTopology& topology,
                 const FaceGeometry& geometry, const FaceTransport& transport,
                 const VertexFaces& vertex_faces, const Scalars& angle, int v, bool& on_boundary);

}  // namespace sspq
