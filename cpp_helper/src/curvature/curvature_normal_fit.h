// curvature_normal_fit: per-face curvature tensor from the normals of neighbouring faces
// (paper Sec. 3.2, Algorithm 2, and the project's variant of it).
//
// Both methods fit, per face f, the symmetric 2 x 2 tensor C minimising
// sum_i |C dr_i - dn_i|^2 over neighbours i, with dn_i = n_i - n_f (unit face normals) and
// dr_i = P_i - P_f (observation points), both projected onto the face frame (e1, e2).
//
// NormalFitMethod::paper (Algorithm 2 as printed): P = circumcenters, neighbours = the faces
//   across the three edges. A boundary face (fewer than three edge neighbours) or one whose
//   neighbours give a rank-deficient system (all dr parallel, e.g. cocircular pairs) falls
//   back to its vertex ring; `support` records which. Two neighbours give four equations
//   for three unknowns, enough in principle, but on a saddle they gave the wrong sign of
//   one curvature on most boundary faces (test BoundaryFacesFallBackToTheirVertexRing).
// NormalFitMethod::ring: neighbours = every face sharing a vertex (about 12), so the dr
//   point in many directions. The observation point of a face is where its normal is the
//   surface's normal: for a triangle inscribed in a quadric with shape operator H, the
//   point c whose H-distance to the three corners is equal ((p_i - c)^T H (p_i - c) the
//   same for all i). That is the circumcenter only where H is umbilic, which is why
//   circumcenters bias the fit elsewhere and degenerate on cocircular pairs
//   (docs/benchmarks/curvature.md). A first fit with centroids gives H; c is then solved
//   per face (least squares, regularised towards the centroid where H is singular, as on
//   a cylinder) and the fit repeated once.
// Input:  V (n x 3), F (m x 3) a validated mesh and its edge topology.
// Output: PrincipalCurvature (see principal_curvature.h for sign and order); a face with
//   no usable neighbourhood (an isolated triangle) gets k1 = k2 = 0, support none.
#pragma once
#include "edge_topology.h"
#include "principal_curvature.h"
#include "triangle_mesh.h"

namespace sspq {

enum class NormalFitMethod { paper, ring };

PrincipalCurvature curvature_normal_fit(const Vertices& V, const Faces& F,
                                        const EdgeTopology& topology, NormalFitMethod method);

}  // namespace sspq
