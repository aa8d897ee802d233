#include "polyline_fairness.h"

#include <vector>

namespace sspq {

Eigen::SparseMatrix<double> polyline_fairness(const VertexRings& rings) {
  const int n = static_cast<int>(rings.on_boundary.size());
  std::vector<Eigen::Triplet<double>> entries;
  int row = 0;
  auto second_difference = [&](int a, int v, int b) {
    entries.emplace_back(row, a, 1.0);
    entries.emplace_back(row, v, -2.0);
    entries.emplace_back(row, b, 1.0);
    ++row;
  };
  for (int v = 0; v < n; ++v) {
    const int* ring = &rings.neighbour[rings.start[v]];
    const int valence = rings.valence(v);
    if (rings.on_boundary[v]) {
      second_difference(ring[0], v, ring[valence - 1]);
    } else if (valence % 2 == 0) {
      for (int k = 0; k < valence / 2; ++k) second_difference(ring[k], v, ring[k + valence / 2]);
    } else {
      entries.emplace_back(row, v, 1.0);
      for (int k = 0; k < valence; ++k) entries.emplace_back(row, ring[k], -1.0 / valence);
      ++row;
    }
  }
  Eigen::SparseMatrix<double> D(row, n);
  D.setFromTriplets(entries.begin(), entries.end());
  return D;
}

}  // namespace sspq
