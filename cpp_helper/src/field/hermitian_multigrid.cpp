#include "hermitian_multigrid.h"

#include <Eigen/CholmodSupport>
#include <cmath>
#include <numeric>

#include "mesh_error.h"

namespace sspq {
namespace {

using Complex = std::complex<double>;

constexpr int kSweeps = 1;                   // Gauss-Seidel sweeps before and after
constexpr int kPairingRounds = 2;            // matchings per level
constexpr int kCoarseEigenIterations = 100;  // on the coarsest level, where they are cheap

// a * b written out: std::complex's operator* takes a slow path guarding against inf/nan
// (Annex G), which halves the speed of the sweeps.
inline Complex times(const Complex& a, const Complex& b) {
  return {a.real() * b.real() - a.imag() * b.imag(), a.real() * b.imag() + a.imag() * b.real()};
}

// Row i of A times x.
inline Complex row_times(const ComplexSparse& A, Eigen::Index i, const Eigen::VectorXcd& x) {
  Complex sum = 0.0;
  for (ComplexSparse::InnerIterator it(A, i); it; ++it) sum += times(it.value(), x(it.col()));
  return sum;
}

// Greedy matching by the strongest normalised connection. Returns the aggregate of each
// node and fills `phase` so that matched connections become -|A_ij| (see the header).
int aggregate(const ComplexSparse& A, const Eigen::VectorXd& diagonal, std::vector<int>& parent,
              Eigen::VectorXcd& phase) {
  const Eigen::Index n = A.rows();
  parent.assign(static_cast<size_t>(n), -1);
  phase = Eigen::VectorXcd::Ones(n);
  int count = 0;
  auto strongest = [&](Eigen::Index i, bool unmatched_only) {
    Eigen::Index best = -1;
    double best_strength = 0.0;
    Complex best_value = 0.0;
    for (ComplexSparse::InnerIterator it(A, i); it; ++it) {
      const Eigen::Index j = it.col();
      if (j == i || (unmatched_only && parent[j] >= 0) || (!unmatched_only && parent[j] < 0))
        continue;
      const double strength = std::abs(it.value()) / std::sqrt(diagonal(i) * diagonal(j));
      if (strength > best_strength) {
        best = j;
        best_strength = strength;
        best_value = it.value();
      }
    }
    return std::make_pair(best, best_value);
  };
  for (Eigen::Index i = 0; i < n; ++i) {
    if (parent[i] >= 0) continue;
    const auto [j, a_ij] = strongest(i, true);
    if (j >= 0) {
      parent[i] = parent[j] = count++;
      phase(j) = -std::abs(a_ij) / a_ij;  // phase(i) = 1
      continue;
    }
    const auto [k, a_ik] = strongest(i, false);
    if (k >= 0) {
      parent[i] = parent[k];
      phase(i) = -std::abs(a_ik) * phase(k) / std::conj(a_ik);
    } else {
      parent[i] = count++;  // no neighbours at all
    }
  }
  return count;
}

// P^H A P for the prolongation P(i, parent[i]) = phase(i).
ComplexSparse galerkin(const ComplexSparse& A, const std::vector<int>& parent,
                       const Eigen::VectorXcd& phase, int n_coarse) {
  std::vector<Eigen::Triplet<Complex>> entries;
  entries.reserve(static_cast<size_t>(A.nonZeros()));
  for (Eigen::Index i = 0; i < A.rows(); ++i)
    for (ComplexSparse::InnerIterator it(A, i); it; ++it)
      entries.emplace_back(parent[i], parent[it.col()],
                           std::conj(phase(i)) * it.value() * phase(it.col()));
  ComplexSparse coarse(n_coarse, n_coarse);
  coarse.setFromTriplets(entries.begin(), entries.end());
  return coarse;
}

}  // namespace

struct HermitianMultigrid::CoarseSolver {
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<Complex>, Eigen::Lower> llt;
};

HermitianMultigrid::Level::Level(ComplexSparse matrix)
    : A(std::move(matrix)),
      diagonal(A.diagonal().real()),
      inverse_diagonal(diagonal.cwiseInverse()),
      b(A.rows()),
      x(A.rows()) {}

HermitianMultigrid::HermitianMultigrid() = default;
HermitianMultigrid::~HermitianMultigrid() = default;

void HermitianMultigrid::compute(const ComplexSparse& A, const Progress& progress,
                                 int coarse_size) {
  if (A.rows() != A.cols()) throw InvalidMeshError("multigrid: the matrix is not square");
  levels_.clear();
  levels_.emplace_back(A);
  while (levels_.back().A.rows() > coarse_size) {
    // A level costs in proportion to its rows, and each has about a quarter of the last.
    progress.report(1.0 - static_cast<double>(levels_.back().A.rows()) / A.rows());
    Level& fine = levels_.back();
    fine.parent.assign(static_cast<size_t>(fine.A.rows()), 0);
    std::iota(fine.parent.begin(), fine.parent.end(), 0);
    fine.phase = Eigen::VectorXcd::Ones(fine.A.rows());
    ComplexSparse coarse = fine.A;
    for (int round = 0; round < kPairingRounds; ++round) {
      std::vector<int> pair_parent;
      Eigen::VectorXcd pair_phase;
      const int n_coarse = aggregate(coarse, coarse.diagonal().real(), pair_parent, pair_phase);
      coarse = galerkin(coarse, pair_parent, pair_phase, n_coarse);
      for (Eigen::Index i = 0; i < fine.A.rows(); ++i) {
        fine.phase(i) *= pair_phase(fine.parent[i]);
        fine.parent[i] = pair_parent[fine.parent[i]];
      }
    }
    if (coarse.rows() > 0.9 * fine.A.rows()) break;  // coarsening stalls: solve here
    levels_.emplace_back(std::move(coarse));
  }
  levels_.back().parent.clear();
  coarse_ = std::make_unique<CoarseSolver>();
  const Eigen::SparseMatrix<Complex> lower = levels_.back().A.triangularView<Eigen::Lower>();
  coarse_->llt.compute(lower);
  if (coarse_->llt.info() != Eigen::Success)
    throw InvalidMeshError("multigrid: the coarse factorisation failed");
}

void HermitianMultigrid::v_cycle(size_t l) const {
  const Level& level = levels_[l];
  const Eigen::VectorXcd& b = level.b;
  Eigen::VectorXcd& x = level.x;
  if (l + 1 == levels_.size()) {
    x = coarse_->llt.solve(b);
    return;
  }
  const ComplexSparse& A = level.A;
  const Eigen::Index n = A.rows();
  auto relax = [&](Eigen::Index i) {
    x(i) += (b(i) - row_times(A, i, x)) * level.inverse_diagonal(i);
  };
  x.setZero();
  for (int sweep = 0; sweep < kSweeps; ++sweep)
    for (Eigen::Index i = 0; i < n; ++i) relax(i);
  const Level& coarse = levels_[l + 1];
  coarse.b.setZero();
  for (Eigen::Index i = 0; i < n; ++i)
    coarse.b(level.parent[i]) += times(std::conj(level.phase(i)), b(i) - row_times(A, i, x));
  v_cycle(l + 1);
  // Aggregates are piecewise constant, so the coarse correction P x_c comes out too small:
  // scale it to minimise the energy along it. Both products are coarse ones, since
  // (P x_c)^H r = x_c^H P^H r and (P x_c)^H A P x_c = x_c^H A_c x_c. (The preconditioner is
  // then nonlinear, hence the flexible conjugate gradients in solve.)
  double energy = 0.0;
  for (Eigen::Index c = 0; c < coarse.A.rows(); ++c)
    energy += (std::conj(coarse.x(c)) * row_times(coarse.A, c, coarse.x)).real();
  const double scale = energy > 0.0 ? coarse.x.dot(coarse.b).real() / energy : 1.0;
  for (Eigen::Index i = 0; i < n; ++i)
    x(i) += scale * times(level.phase(i), coarse.x(level.parent[i]));
  for (int sweep = 0; sweep < kSweeps; ++sweep)
    for (Eigen::Index i = n - 1; i >= 0; --i) relax(i);
}

Eigen::VectorXcd HermitianMultigrid::coarse_smallest_eigenvector(
    const Eigen::VectorXd& mass, const Eigen::VectorXcd& start) const {
  Eigen::VectorXd coarse_mass = mass;
  Eigen::VectorXcd x = start;
  for (size_t l = 0; l + 1 < levels_.size(); ++l) {
    const Level& level = levels_[l];
    const Eigen::Index n_coarse = levels_[l + 1].A.rows();
    Eigen::VectorXd next_mass = Eigen::VectorXd::Zero(n_coarse);
    Eigen::VectorXcd next_x = Eigen::VectorXcd::Zero(n_coarse);
    for (Eigen::Index i = 0; i < level.A.rows(); ++i) {
      next_mass(level.parent[i]) += coarse_mass(i);  // |phase| = 1
      next_x(level.parent[i]) += coarse_mass(i) * std::conj(level.phase(i)) * x(i);
    }
    coarse_mass.swap(next_mass);
    x.swap(next_x);
  }
  for (int iteration = 0; iteration < kCoarseEigenIterations; ++iteration) {
    x = coarse_->llt.solve((coarse_mass.array() * x.array()).matrix());
    x /= x.norm();
  }
  for (size_t l = levels_.size() - 1; l-- > 0;) {
    const Level& level = levels_[l];
    Eigen::VectorXcd finer(level.A.rows());
    for (Eigen::Index i = 0; i < level.A.rows(); ++i)
      finer(i) = level.phase(i) * x(level.parent[i]);
    x.swap(finer);
  }
  return x;
}

int HermitianMultigrid::solve(const Eigen::VectorXcd& b, Eigen::VectorXcd& x, double tolerance,
                              int max_iterations, const Progress& progress) const {
  const ComplexSparse& A = levels_.front().A;
  const Eigen::Index n = A.rows();
  const double b_norm = b.norm();
  if (b_norm == 0.0) {
    x.setZero(n);
    return 0;
  }
  if (x.size() != n) x.setZero(n);
  Eigen::VectorXcd r(n), z, p, Ap(n), r_previous;
  for (Eigen::Index i = 0; i < n; ++i) r(i) = b(i) - row_times(A, i, x);
  const Level& top = levels_.front();
  auto precondition = [&] {
    top.b = r;
    v_cycle(0);
    z = top.x;
  };
  precondition();
  p = z;
  double rz = r.dot(z).real();
  int iteration = 0;
  // Share done: how much of the residual's way down to the tolerance, on a log scale.
  const double start_norm = r.norm();
  const double way_down = std::log(tolerance * b_norm / start_norm);
  for (double r_norm = start_norm; iteration < max_iterations && r_norm > tolerance * b_norm;
       r_norm = r.norm()) {
    progress.report(std::log(r_norm / start_norm) / way_down);
    for (Eigen::Index i = 0; i < n; ++i) Ap(i) = row_times(A, i, p);
    const double alpha = rz / p.dot(Ap).real();
    x += alpha * p;
    r_previous = r;
    r -= alpha * Ap;
    precondition();
    // Flexible (Polak-Ribiere) update: the preconditioner varies from step to step.
    const double rz_next = r.dot(z).real();
    const double beta = (rz_next - r_previous.dot(z).real()) / rz;
    p = z + beta * p;
    rz = rz_next;
    ++iteration;
  }
  return iteration;
}

}  // namespace sspq
