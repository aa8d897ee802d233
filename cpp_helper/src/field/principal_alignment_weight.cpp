#include "principal_alignment_weight.h"

namespace sspq {

Scalars principal_alignment_weight(const Scalars& k1, const Scalars& k2, double length_scale,
                                   double strength, double eps) {
  const double floor = 1.0 / length_scale, free_anisotropy = (eps - 1.0) / (eps + 1.0);
  const Eigen::ArrayXd anisotropy =
      (k2 - k1).array().abs() / (k1.array().abs() + k2.array().abs() + floor);
  const Eigen::ArrayXd free_falloff =
      free_anisotropy > 0.0 ? (anisotropy / free_anisotropy).min(1.0).square().eval()
                            : Eigen::ArrayXd::Ones(anisotropy.size());
  return (strength * floor * floor) * (anisotropy.square() * free_falloff).matrix();
}

}  // namespace sspq
