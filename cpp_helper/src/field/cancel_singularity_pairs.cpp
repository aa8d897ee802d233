#include "cancel_singularity_pairs.h"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <complex>
#include <cstdlib>
#include <vector>

#include "cross_field.h"
#include "vertex_index.h"

namespace sspq {
namespace {

using Complex = std::complex<double>;

constexpr int kMaxRounds = 4;
constexpr int kMaxRegionFaces = 20000;

struct Pair {
  int a, b;
  double distance;
};

}  // namespace

CancelledField cancel_singularity_pairs(const Vertices& V, const Faces& F,
                                        const EdgeTopology& topology,
                                        const FaceGeometry& geometry,
                                        const FaceTransport& transport,
                                        const VertexFaces& vertex_faces, const Scalars& angle,
                                        const CrossFieldSingularities& singularities,
                                        double cancel_distance, const Progress& progress) {
  const int m = static_cast<int>(F.rows());
  CancelledField result{angle, singularities, 0};
  if (!(cancel_distance > 0.0)) return result;
  const double h = std::sqrt(geometry.area.mean() * 4.0 / std::sqrt(3.0));
  Scalars& theta = result.angle;

  // Sum of |index| (in quarter turns) over the given vertices.
  auto absolute_index = [&](const std::vector<int>& vertices) {
    int sum = 0;
    bool on_boundary = false;
    for (int v : vertices)
      sum += std::abs(vertex_index(V, F, topology, geometry, transport, vertex_faces, theta, v,
                                   on_boundary));
    return sum;
  };

  std::vector<int> in_region(static_cast<size_t>(m), -1);  // local index, or -1
  std::vector<char> claimed(static_cast<size_t>(m), 0);
  for (int round = 0; round < kMaxRounds; ++round) {
    const Progress this_round =
        progress.part(static_cast<double>(round) / kMaxRounds,
                      static_cast<double>(round + 1) / kMaxRounds);
    if (round > 0)
      result.singularities =
          cross_field_singularities(V, F, topology, geometry, transport, vertex_faces, theta);
    const CrossFieldSingularities& s = result.singularities;
    std::vector<Pair> candidates;
    for (size_t i = 0; i < s.vertex.size(); ++i)
      for (size_t j = i + 1; j < s.vertex.size(); ++j) {
        if (s.quarter_turns[i] * s.quarter_turns[j] >= 0) continue;
        const double d = (V.row(s.vertex[i]) - V.row(s.vertex[j])).norm();
        if (d < cancel_distance) candidates.push_back({s.vertex[i], s.vertex[j], d});
      }
    std::sort(candidates.begin(), candidates.end(),
              [](const Pair& x, const Pair& y) { return x.distance < y.distance; });
    std::vector<char> paired(static_cast<size_t>(V.rows()), 0);
    std::fill(claimed.begin(), claimed.end(), 0);
    int kept = 0;
    for (size_t tried = 0; tried < candidates.size(); ++tried) {
      const Pair& pair = candidates[tried];
      this_round.report(static_cast<double>(tried) / candidates.size());
      if (paired[pair.a] || paired[pair.b]) continue;
      // The region: faces near the pair's midpoint, grown across edges from both vertices.
      const Eigen::Vector3d middle = 0.5 * (V.row(pair.a) + V.row(pair.b)).transpose();
      const double radius = 0.75 * pair.distance + 2.0 * h;
      std::vector<int> region;
      bool blocked = false;
      auto add = [&](int f) {
        if (in_region[f] >= 0) return;
        if (claimed[f]) blocked = true;
        in_region[f] = static_cast<int>(region.size());
        region.push_back(f);
      };
      for (int v : {pair.a, pair.b})
        for (int k = vertex_faces.start[v]; k < vertex_faces.start[v + 1]; ++k)
          add(vertex_faces.index[k]);
      for (size_t head = 0; head < region.size() && region.size() < kMaxRegionFaces; ++head)
        for (int i = 0; i < 3; ++i) {
          const int g = topology.face_across(region[head], i);
          if (g >= 0 && in_region[g] < 0 &&
              (geometry.centroid.row(g).transpose() - middle).norm() <= radius)
            add(g);
        }
      std::vector<int> vertices;
      for (int f : region)
        for (int c = 0; c < 3; ++c) vertices.push_back(F(f, c));
      std::sort(vertices.begin(), vertices.end());
      vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
      const bool grown_out = region.size() >= kMaxRegionFaces;
      const int before = blocked || grown_out ? 0 : absolute_index(vertices);

      if (before > 0) {
        // Smoothest field in the region with the field around it fixed.
        const int n = static_cast<int>(region.size());
        std::vector<Eigen::Triplet<Complex>> entries;
        Eigen::VectorXd diagonal = Eigen::VectorXd::Zero(n);
        Eigen::VectorXcd rhs = Eigen::VectorXcd::Zero(n);
        for (int i = 0; i < n; ++i) {
          const int f = region[i];
          for (int k = 0; k < 3; ++k) {
            const int e = transport.edge_of(f, k);
            if (e < 0) continue;
            const int g = topology.face_across(f, k);
            const double w = transport.weight(e);
            // z_g ~ r z_f with r the transport from f to g.
            const Complex r = std::polar(1.0, 4.0 * transport.rotation_from(e, f));
            diagonal(i) += w;
            if (in_region[g] >= 0)
              entries.emplace_back(in_region[g], i, -w * r);
            else
              rhs(i) += w * std::conj(r) * std::polar(1.0, 4.0 * theta(g));
          }
        }
        for (int i = 0; i < n; ++i) entries.emplace_back(i, i, diagonal(i) * (1.0 + 1e-10));
        Eigen::SparseMatrix<Complex> A(n, n);
        A.setFromTriplets(entries.begin(), entries.end());
        Eigen::SimplicialLDLT<Eigen::SparseMatrix<Complex>, Eigen::Lower> ldlt(A);
        const Eigen::VectorXcd z = ldlt.solve(rhs);
        if (ldlt.info() == Eigen::Success && z.allFinite()) {
          std::vector<double> old(static_cast<size_t>(n));
          for (int i = 0; i < n; ++i) {
            old[i] = theta(region[i]);
            theta(region[i]) = wrap_quarter_turn(std::arg(z(i)) / 4.0);
          }
          if (absolute_index(vertices) < before) {
            ++kept;
            paired[pair.a] = paired[pair.b] = 1;
            for (int f : region) claimed[f] = 1;
          } else {
            for (int i = 0; i < n; ++i) theta(region[i]) = old[i];
          }
        }
      }
      for (int f : region) in_region[f] = -1;
    }
    result.cancelled_pairs += kept;
    if (kept == 0) return result;  // the singularities of this round are the final ones
  }
  result.singularities =
      cross_field_singularities(V, F, topology, geometry, transport, vertex_faces, theta);
  return result;
}

}  // namespace sspq
