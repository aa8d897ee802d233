#include "comb_cross_field.h"

#include <vector>

#include "cross_field.h"

namespace sspq {

Scalars comb_cross_field(const EdgeTopology& topology, const FaceTransport& transport,
                         const Scalars& angle, const Scalars& reference_angle) {
  const Eigen::Index m = angle.size();
  Scalars combed = angle;
  std::vector<char> done(static_cast<size_t>(m), 0);
  std::vector<int> queue;
  queue.reserve(static_cast<size_t>(m));
  for (Eigen::Index seed = 0; seed < m; ++seed) {
    if (done[seed]) continue;
    combed(seed) =
        wrap_full_turn(reference_angle(seed) + wrap_quarter_turn(angle(seed) - reference_angle(seed)));
    done[seed] = 1;
    queue.assign(1, static_cast<int>(seed));
    for (size_t head = 0; head < queue.size(); ++head) {
      const int f = queue[head];
      for (int i = 0; i < 3; ++i) {
        const int g = topology.face_across(f, i);
        if (g < 0 || done[g]) continue;
        // The labelling of g closest to f's vector carried across the edge.
        const double carried = combed(f) + transport.rotation_from(transport.edge_of(f, i), f);
        combed(g) = wrap_full_turn(carried + wrap_quarter_turn(angle(g) - carried));
        done[g] = 1;
        queue.push_back(g);
      }
    }
  }
  return combed;
}

}  // namespace sspq
