#include "conjugate_directions.h"

#include <cmath>

namespace sspq {

FieldDirections conjugate_directions(const Scalars& k1, const Scalars& k2, const Vectors3& d1,
                                     const Vectors3& d2, const Vectors3& c1, const Vectors3& c2,
                                     const std::vector<char>& is_free) {
  FieldDirections field{c1, c2};
  for (Eigen::Index f = 0; f < c1.rows(); ++f) {
    if (!is_free[f]) continue;
    const double a = c1.row(f).dot(d1.row(f)), b = c1.row(f).dot(d2.row(f));
    const double s1 = 1.0 / std::sqrt(std::abs(k1(f))), s2 = 1.0 / std::sqrt(std::abs(k2(f)));
    field.u.row(f) = (a * s1 * d1.row(f) + b * s2 * d2.row(f)).normalized();
    field.v.row(f) = (-b * s1 * d1.row(f) + a * s2 * d2.row(f)).normalized();
  }
  return field;
}

}  // namespace sspq
