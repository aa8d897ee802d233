// conjugate_directions: the field directions (u, v) per face from a smoothed cross (c1, c2):
// on free faces the cross stretched by the paper's matrix S (Eq. 6), on fixed faces the
// cross itself (paper Secs. 3.4, 3.5; algorithm notes Sec. 4).
//
// Input:  principal curvatures k1, k2 (m) and unit directions d1, d2 (m x 3) with
//         d1 x d2 = n (principal_curvature.h); the cross as unit vectors c1 and c2 = n x c1
//         (m x 3, in the face planes); the free-face flags (free_faces).
// Output: u, v (m x 3), unit vectors in the face planes. On a free face
//   S = d1 d1^T / sqrt|k1| + d2 d2^T / sqrt|k2| + n n^T, u = S c1 / |S c1|, v = S c2 / |S c2|.
//   With c1 = a d1 + b d2 and c2 = -b d1 + a d2:
//   u^T C v = a b (k2 / |k2| - k1 / |k1|) = 0, since k1 and k2 have the same sign on a free
//   face: u and v are conjugate. u, v are built in the (d1, d2) frame so that this holds to
//   round-off. The absolute values only fix the orientation: S C S = sign(k) (I - n n^T).
//   On a fixed face u = c1, v = c2. The labelling is kept (S maps c1, c2, -c1, -c2 to
//   u, v, -u, -v), so the cross's matchings are the matchings of (u, v).
#pragma once
#include <vector>

#include "triangle_mesh.h"

namespace sspq {

struct FieldDirections {
  Vectors3 u, v;
};

FieldDirections conjugate_directions(const Scalars& k1, const Scalars& k2, const Vectors3& d1,
                                     const Vectors3& d2, const Vectors3& c1, const Vectors3& c2,
                                     const std::vector<char>& is_free);

}  // namespace sspq
