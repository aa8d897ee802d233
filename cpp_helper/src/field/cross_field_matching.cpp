#include "cross_field_matching.h"

#include <cmath>

#include "cross_field.h"

namespace sspq {

Faces cross_field_matching(const EdgeTopology& topology, const FaceTransport& transport,
                           const Scalars& angle) {
  const Eigen::Index m = angle.size();
  Faces matching = Faces::Constant(m, 3, -1);
  for (Eigen::Index f = 0; f < m; ++f)
    for (int i = 0; i < 3; ++i) {
      const int g = topology.face_across(f, i);
      if (g < 0) continue;
      const double turn = angle(g) - angle(f) -
                          transport.rotation_from(transport.edge_of(f, i), static_cast<int>(f));
      const long p = std::lround((turn - wrap_quarter_turn(turn)) / kQuarterTurn);
      matching(f, i) = static_cast<int>(((p % 4) + 4) % 4);
    }
  return matching;
}

}  // namespace sspq
