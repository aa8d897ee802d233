#include "cross_field_smooth.h"

#include <complex>
#include <vector>

#include "cross_field.h"
#include "hermitian_multigrid.h"

namespace sspq {
namespace {

using Complex = std::complex<double>;

constexpr double kTolerance = 1e-3;        // relative residual of each solve
constexpr int kMaxIterations = 200;        // 13 to 23 are needed (hermitian_multigrid.h)
// Shares of the time on the 200k-face dome: assembling the matrix, building the solver's
// hierarchy, solving.
constexpr double kAssembled = 0.15, kSetUp = 0.41;
constexpr double kNegligibleAlignment = 1e-6;  // sum of A_f omega_f (dimensionless)
constexpr int kInverseIterations = 2;
constexpr double kInverseIterationTolerance = 1e-2;

// Position of each face in a breadth-first order of the faces (across interior edges): the
// unknowns of neighbouring faces end up close in memory, which speeds up the solver's
// sweeps about twofold on meshes whose faces come in no particular order.
std::vector<int> breadth_first_positions(const FaceTransport& transport, Eigen::Index m) {
  std::vector<int> start(static_cast<size_t>(m) + 1, 0), neighbour(2 * transport.weight.size());
  for (Eigen::Index e = 0; e < transport.weight.size(); ++e) {
    ++start[transport.faces(e, 0) + 1];
    ++start[transport.faces(e, 1) + 1];
  }
  for (Eigen::Index f = 0; f < m; ++f) start[f + 1] += start[f];
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (Eigen::Index e = 0; e < transport.weight.size(); ++e) {
    const int a = transport.faces(e, 0), b = transport.faces(e, 1);
    neighbour[fill[a]++] = b;
    neighbour[fill[b]++] = a;
  }
  std::vector<int> position(static_cast<size_t>(m), -1), queue;
  queue.reserve(static_cast<size_t>(m));
  for (Eigen::Index seed = 0; seed < m; ++seed) {
    if (position[seed] >= 0) continue;
    position[seed] = static_cast<int>(queue.size());
    queue.push_back(static_cast<int>(seed));
    for (size_t head = queue.size() - 1; head < queue.size(); ++head)
      for (int k = start[queue[head]]; k < start[queue[head] + 1]; ++k)
        if (position[neighbour[k]] < 0) {
          position[neighbour[k]] = static_cast<int>(queue.size());
          queue.push_back(neighbour[k]);
        }
  }
  return position;
}

}  // namespace

Scalars cross_field_smooth(const FaceGeometry& geometry, const FaceTransport& transport,
                           const Scalars& target_angle, const Scalars& alignment_weight,
                           const Progress& progress) {
  const Eigen::Index m = geometry.area.size(), edges = transport.weight.size();
  const std::vector<int> position = breadth_first_positions(transport, m);
  Eigen::VectorXd diagonal = Eigen::VectorXd::Zero(m);
  std::vector<Eigen::Triplet<Complex>> entries;
  entries.reserve(static_cast<size_t>(m + 2 * edges));
  for (Eigen::Index e = 0; e < edges; ++e) {
    const int a = position[transport.faces(e, 0)], b = position[transport.faces(e, 1)];
    const double w = transport.weight(e);
    const Complex r = std::polar(1.0, 4.0 * transport.rotation(e));
    diagonal(a) += w;
    diagonal(b) += w;
    entries.emplace_back(b, a, -w * r);
    entries.emplace_back(a, b, -w * std::conj(r));
  }
  Eigen::VectorXcd rhs(m), target(m);
  Eigen::VectorXd mass(m);
  for (Eigen::Index f = 0; f < m; ++f) {
    const int i = position[f];
    const double alignment = geometry.area(f) * alignment_weight(f);
    target(i) = std::polar(1.0, 4.0 * target_angle(f));
    rhs(i) = alignment * target(i);
    mass(i) = geometry.area(f);
    // The 1e-10 keeps the matrix definite where the connection is flat and nothing aligns,
    // the 1e-12 on a face without neighbours (the diagonal is of order 1).
    entries.emplace_back(i, i, diagonal(i) * (1.0 + 1e-10) + alignment + 1e-12);
  }
  ComplexSparse A(m, m);
  A.setFromTriplets(entries.begin(), entries.end());
  progress.report(kAssembled);
  HermitianMultigrid solver;
  solver.compute(A, progress.part(kAssembled, kSetUp));

  Eigen::VectorXcd z;
  if (geometry.area.dot(alignment_weight) >= kNegligibleAlignment) {
    solver.solve(rhs, z, kTolerance, kMaxIterations, progress.part(kSetUp, 1.0));
  } else {
    z = solver.coarse_smallest_eigenvector(mass, target);
    const double share = (1.0 - kSetUp) / kInverseIterations;
    for (int iteration = 0; iteration < kInverseIterations; ++iteration) {
      z /= z.norm();
      const Eigen::VectorXcd mass_z = (mass.array() * z.array()).matrix();
      // Start from the multiple of z closest to the new iterate in the energy norm.
      z *= z.dot(mass_z) / z.dot(A * z);
      solver.solve(mass_z, z, kInverseIterationTolerance, kMaxIterations,
                   progress.part(kSetUp + iteration * share, kSetUp + (iteration + 1) * share));
    }
  }
  Scalars angle(m);
  for (Eigen::Index f = 0; f < m; ++f)
    angle(f) = wrap_quarter_turn(std::arg(z(position[f])) / 4.0);
  return angle;
}

}  // namespace sspq
