// cross_field_singularities: the singular vertices of a cross field and their indices.
//
// Input:  V, F a validated mesh, its edge topology, face geometry, face transport and
//         vertex faces, and the cross field as one angle per face (cross_field.h).
// Output: vertex, quarter_turns, on_boundary: every vertex whose index is not zero, its
//   index in quarter turns (index = quarter_turns / 4), and whether it lies on the boundary.
// Index of an interior vertex: (K + sum of delta) / 2 pi, K = 2 pi - sum of its corner
// angles (angle defect), delta the turn of the field relative to transport across each edge
// of its one-ring, counter-clockwise, reduced to [-pi/4, pi/4).
// Index of a boundary vertex (the boundary's turning counted, so that indices stay
// multiples of 1/4): (k_g + sum of delta + psi_out - psi_in) / 2 pi over its fan, where
// k_g = pi - sum of its corner angles is the boundary's turning and psi_in, psi_out are the
// field's angles to the incoming and outgoing boundary edge reduced to [-pi/4, pi/4).
// The psi terms cancel along each boundary loop, so the indices of all vertices sum to the
// Euler characteristic V - E + F exactly (Gauss-Bonnet; Poincare-Hopf with boundary). A
// field aligned with the boundary has index +1/4 at a 90-degree convex corner.
// A vertex whose faces form several fans (pinched) sums over them. The labelling of the
// crosses does not matter. Vertices in parallel (OpenMP).
#pragma once
#include <vector>

#include "edge_topology.h"
#include "face_geometry.h"
#include "face_transport.h"
#include "triangle_mesh.h"
#include "vertex_faces.h"

namespace sspq {

struct CrossFieldSingularities {
  std::vector<int> vertex, quarter_turns;
  std::vector<char> on_boundary;
};

CrossFieldSingularities cross_field_singularities(const Vertices& V, const Faces& F,
                                                  const EdgeTopology& topology,
                                                  const FaceGeometry& geometry,
                                                  const FaceTransport& transport,
                                                  const VertexFaces& vertex_faces,
                                                  const Scalars& angle);

}  // namespace sspq
