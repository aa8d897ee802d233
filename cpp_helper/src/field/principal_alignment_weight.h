// principal_alignment_weight: how strongly the smoothed cross field is held to the principal
// directions on each face.
//
// Input:  k1, k2 (m) principal curvatures (1 / length); length_scale L (length; the caller
//         passes the bounding-box diagonal); strength lambda (dimensionless); eps, the
//         free-face threshold (free_faces).
// Output: omega_f = lambda / L^2 * a_f^2 * min(1, a_f / a_eps)^2 (1 / length^2), with the
//         relative anisotropy a_f = |k2 - k1| / (|k1| + |k2| + 1 / L) in [0, 1) and
//         a_eps = (eps - 1) / (eps + 1), the anisotropy of a face at the free threshold.
// Why: the error of an estimated principal direction is about the error of the tensor over
// the curvature gap, i.e. inversely proportional to a, so a^2 is the inverse-variance
// weight. On fixed faces the field must follow the principal directions, because there
// its conjugacy is exactly its alignment (a turn by t leaves u^T C v = (k2 - k1) sin 2t / 2);
// on free faces the stretch makes any cross conjugate, so there only smoothness matters and
// the weight falls off faster, with the extra factor (a / a_eps)^2. The 1 / L floor keeps
// nearly flat faces, whose directions are noise, from counting as anisotropic. On a face with
// a = 1 the field may leave the principal directions over a healing length of about
// L / sqrt(lambda). omega has the units of the field energy's density, so the field depends
// neither on the mesh's scale nor on its resolution.
#pragma once
#include "triangle_mesh.h"

namespace sspq {

Scalars principal_alignment_weight(const Scalars& k1, const Scalars& k2, double length_scale,
                                   double strength, double eps);

}  // namespace sspq
