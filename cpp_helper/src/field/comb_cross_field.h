// comb_cross_field: relabel a cross field so that neighbouring faces agree.
//
// Input:  F's edge topology, face transport, the cross angle per face, and per face a
//         reference angle (the principal direction d1's) that picks the labelling of the
//         first face of each connected component.
// Output: the same crosses with a labelling (each angle changed by a multiple of pi/2)
//         such that every edge of a breadth-first spanning tree of the faces has matching
//         0, and the first face's vector c lies within 45 degrees of its reference. So the
//         labelled vector c follows d1 wherever the field does, and the matchings are
//         non-zero only on the edges the tree does not cross (around singularities).
#pragma once
#include "edge_topology.h"
#include "face_transport.h"
#include "triangle_mesh.h"

namespace sspq {

Scalars comb_cross_field(const EdgeTopology& topology, const FaceTransport& transport,
                         const Scalars& angle, const Scalars& reference_angle);

}  // namespace sspq
