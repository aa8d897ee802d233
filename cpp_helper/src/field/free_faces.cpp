#include "free_faces.h"

#include <algorithm>
#include <cmath>

namespace sspq {

std::vector<char> free_faces(const Scalars& k1, const Scalars& k2, double eps) {
  std::vector<char> result(static_cast<size_t>(k1.size()));
  for (Eigen::Index f = 0; f < k1.size(); ++f) {
    const double a = std::abs(k1(f)), b = std::abs(k2(f));
    // The ratio test multiplied out, so that k = 0 needs no division.
    result[f] = k1(f) * k2(f) > 0.0 && std::max(a, b) < eps * std::min(a, b);
  }
  return result;
}

}  // namespace sspq
