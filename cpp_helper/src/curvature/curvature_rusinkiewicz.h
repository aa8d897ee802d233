// curvature_rusinkiewicz: per-face curvature tensor of Rusinkiewicz (3DPVT 2004), the
// baseline of the paper's Fig. 8.
//
// Input:  V (n x 3), F (m x 3) a validated mesh.
// Vertex normals are averages of the incident face normals with Max's weights (the
// corner's cross product over the squared lengths of its two edges), as in trimesh2. Per
// face, each edge e_j = v_b - v_a gives C e_j = n_b - n_a in the face frame: six equations
// for the three entries of the symmetric tensor, solved by least squares. No neighbours are
// needed, so boundary faces need no fallback (their vertex normals are one-sided).
// Output: PrincipalCurvature with the same sign and order as curvature_normal_fit; support
// is edge_neighbours for every face (the face's own edges).
#pragma once
#include "principal_curvature.h"
#include "triangle_mesh.h"

namespace sspq {

PrincipalCurvature curvature_rusinkiewicz(const Vertices& V, const Faces& F);

}  // namespace sspq
