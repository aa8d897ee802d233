// curvature_normal_fit: per-face curvature tensor from the normals of neighbouring faces
// (paper Sec. 3.2, Algorithm 2, and a variant over the vertex ring).
//
// Input:  V (n x 3), F (m x 3) a validated mesh, its edge topology, and the neighbourhood:
//   - edge_neighbours ("paper"): the faces across the three edges, as printed. A boundary
//     face (fewer than three edge neighbours), or one whose neighbours give a rank-deficient
//     system (all observation displacements parallel), falls back to its vertex ring;
//     `support` records which was used. Two neighbours give four equations for three
//     unknowns, enough in principle, but on a saddle they gave the wrong sign of one
//     curvature on most boundary faces (test BoundaryFacesFallBackToTheirVertexRing).
//   - vertex_ring ("ring"): every face sharing a vertex (about 12 inside the mesh), which
//     gives displacements in many directions and no bias towards the edge directions.
// For each neighbour i: dr_i = O_i - O (circumcenters), dn_i = n_i - n (unit face normals),
// both projected onto the face frame (e1, e2); C minimises sum_i |C dr_i - dn_i|^2 over
// symmetric 2 x 2 matrices (3 unknowns, 2 equations per neighbour, normal equations).
// Output: PrincipalCurvature (see principal_curvature.h for sign and order).
#pragma once
#include "edge_topology.h"
#include "principal_curvature.h"
#include "triangle_mesh.h"

namespace sspq {

enum class NormalFitNeighbourhood { edge_neighbours, vertex_ring };

PrincipalCurvature curvature_normal_fit(const Vertices& V, const Faces& F,
                                        const EdgeTopology& topology,
                                        NormalFitNeighbourhood neighbourhood);

}  // namespace sspq
