// cross_field_matching: the matchings (period jumps) of a labelled cross field across the
// interior edges.
//
// Input:  F's edge topology, face transport, the cross angle per face (cross_field.h).
// Output: matching (m x 3): for the edge from F(f, i) to F(f, (i + 1) % 3) with g on its
//   other side, the p in 0..3 such that g's labelled vector c_g is the transport of c_f
//   turned by p quarter turns counter-clockwise about the normal; -1 on the boundary. Seen
//   from g the matching of the same edge is (4 - p) % 4. Combing (comb_cross_field) makes
//   most of them 0; relabelling a face changes its matchings but no index.
#pragma once
#include "edge_topology.h"
#include "face_transport.h"
#include "triangle_mesh.h"

namespace sspq {

Faces cross_field_matching(const EdgeTopology& topology, const FaceTransport& transport,
                           const Scalars& angle);

}  // namespace sspq
