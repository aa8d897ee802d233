// free_faces: which faces are free, i.e. nearly umbilic, so that their principal directions
// are ill-defined and the field there is a stretched cross (paper Sec. 3.4, with the
// threshold as corrected in the project's algorithm notes, Sec. 3: the printed
// min/max < eps with eps = sqrt(3) would make every synclastic face free).
//
// Input:  k1, k2 (m) principal curvatures; eps >= 1, the largest ratio
//         max(|k1|, |k2|) / min(|k1|, |k2|) of a free face (default sqrt(3)).
// Output: per face 1 if k1 k2 > 0 and max(|k1|, |k2|) < eps min(|k1|, |k2|), else 0 (fixed:
//         anticlastic, flat in a direction, or too anisotropic).
#pragma once
#include <vector>

#include "triangle_mesh.h"

namespace sspq {

std::vector<char> free_faces(const Scalars& k1, const Scalars& k2, double eps);

}  // namespace sspq
