// cross_field_smooth: the smoothest cross field that follows target directions where they
// are trusted, from one sparse Hermitian solve (Knoeppel et al. 2013, "Globally optimal
// direction fields", with the alignment as a penalty).
//
// Input:  face geometry (areas), face transport (rotations, edge weights), and per face a
//         target cross angle (cross_field.h) and an alignment weight omega >= 0 in
//         1 / length^2 (0: free to turn; see principal_alignment_weight).
// A cross is the complex number z = exp(4 i theta), which does not depend on the labelling.
// The field minimises the quadratic energy
//   E(z) = sum_e w_e |z_b - exp(4 i rho_e) z_a|^2 + sum_f A_f omega_f |z_f - q_f|^2,
// q_f = exp(4 i theta_target), a discrete int |grad z|^2 + omega |z - q|^2 dA, so it depends
// neither on the mesh's scale nor, to first order, on its resolution. Its minimiser solves
// (L + A Omega) z = A Omega q (HermitianMultigrid, relative residual 1e-3: the angles then
// agree with the exact minimiser's to 1e-3 degrees). The magnitude of z is free: it drops
// where the targets disagree, which is where singularities go, and the field is the
// normalised result, theta_f = arg(z_f) / 4.
// Negligible alignment (sum of A_f omega_f below 1e-6, e.g. a sphere, whose estimated
// principal directions are noise, or a plane): the right-hand side carries no information,
// so the field is the smoothest one instead, the eigenvector of the smallest eigenvalue of
// (L + A Omega) z = mu A z: inverse iteration on the solver's coarsest level
// (HermitianMultigrid::coarse_smallest_eigenvector), then 2 inverse iterations on the mesh
// (relative residual 1e-2). On a sphere the smoothest cross fields have 8 singularities of
// index 1/4.
// Progress: the solver's set-up, then its iterations (see HermitianMultigrid).
// Output: the angle per face, in [-pi/4, pi/4). Throws Cancelled when progress asks to stop.
#pragma once
#include "face_geometry.h"
#include "face_transport.h"
#include "progress_callback.h"
#include "triangle_mesh.h"

namespace sspq {

Scalars cross_field_smooth(const FaceGeometry& geometry, const FaceTransport& transport,
                           const Scalars& target_angle, const Scalars& alignment_weight,
                           const Progress& progress = {});

}  // namespace sspq
