// principal_cross_field: the smoothed principal cross field of a triangle mesh (paper
// Sec. 3.3), with its matchings and singularities and those of the raw principal field.
//
// Input:  V, F a validated mesh with its edge topology; per face the principal curvatures
//         k1, k2 (1 / length) and the unit direction d1 (m x 3, in the face plane), as in
//         principal_curvature.h; the parameters below.
// Steps: the targets are the principal crosses (d1, d2), weighted by
// principal_alignment_weight; cross_field_smooth solves for the field;
// cancel_singularity_pairs removes the pairs the global solve left (noisy principal
// directions pin them); comb_cross_field labels the result so that c1 follows d1.
// Output: the combed angle per face and the field as unit 3D vectors c1, c2 = n x c1; its
// matchings; the singularities of the raw principal field (the crosses of d1), after the
// global solve (count only) and of the result; the pairs cancelled; the smoothness
// energies (cross_field_energy) of the raw field and of the result; the alignment weights.
// Progress: between the steps and inside the solve and the pair moves, which take most of
// the time. Throws Cancelled when progress asks to stop.
#pragma once
#include <cmath>

#include "cross_field_singularities.h"
#include "edge_topology.h"
#include "progress_callback.h"
#include "triangle_mesh.h"

namespace sspq {

struct CrossFieldParameters {
  double alignment = 1e4;             // strength lambda of principal_alignment_weight
  double eps = std::sqrt(3.0);        // free-face threshold (free_faces)
  double cancel_distance = 0.05;      // of the bounding-box diagonal; 0: no pair moves
};

struct PrincipalCrossField {
  Scalars angle, alignment_weight;
  Vectors3 c1, c2;
  Faces matching;  // of the result (cross_field_matching)
  CrossFieldSingularities raw, smoothed;
  int solved_singularity_count = 0, cancelled_pairs = 0;
  double raw_energy = 0.0, smoothed_energy = 0.0;
};

PrincipalCrossField principal_cross_field(const Vertices& V, const Faces& F,
                                          const EdgeTopology& topology, const Scalars& k1,
                                          const Scalars& k2, const Vectors3& d1,
                                          const CrossFieldParameters& parameters,
                                          const Progress& progress = {});

}  // namespace sspq
