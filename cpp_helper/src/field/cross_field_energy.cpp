#include "cross_field_energy.h"

#include <cmath>

namespace sspq {

double cross_field_energy(const FaceTransport& transport, const Scalars& angle) {
  double energy = 0.0;
  for (Eigen::Index e = 0; e < transport.weight.size(); ++e) {
    const double delta =
        angle(transport.faces(e, 1)) - angle(transport.faces(e, 0)) - transport.rotation(e);
    const double s = std::sin(2.0 * delta);
    energy += 4.0 * transport.weight(e) * s * s;
  }
  return energy;
}

}  // namespace sspq
