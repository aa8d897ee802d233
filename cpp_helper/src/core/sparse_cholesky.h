// SparseCholesky: one CHOLMOD factorisation of a sparse symmetric positive definite matrix,
// reused for many right-hand sides. The mixed-integer parameterisation (Python,
// sspq_workbench/integer_grid_map.py) solves with one matrix for every integer variable of
// its Schur complement and for every rounding step.
// Input: the n x n matrix in compressed sparse column form (col_start: n + 1 offsets,
// row: row index per entry, value: per entry), as scipy.sparse.csc_matrix holds it. Only the
// lower triangle is read, so the full symmetric matrix and its lower half both work.
// Supernodal LL^T, so an indefinite matrix fails instead of being factored as LDL^T.
// refactor(value): the same for a matrix of the same pattern (col_start, row) with new values,
// reusing the fill-reducing ordering and symbolic analysis (the parameterisation's flip repair
// refactors the same pattern with other face weights several times).
// solve(B): X with A X = B for B with n rows (column-major, any number of columns).
// Bounded work: after the ordering and symbolic analysis, and before any numeric work,
// CHOLMOD's own prediction of the factor's entries and floating-point operations is checked
// against kMaxFactorEntries and kMaxFactorFlops (ResourceLimitError beyond either): a vertex
// where thousands of bars meet makes a dense block that no ordering avoids.
// Throws std::invalid_argument for malformed input, NotPositiveDefiniteError when CHOLMOD
// finds the matrix not positive definite (a singular or indefinite system),
// ResourceLimitError for a factorisation beyond the limits.
#pragma once
#include <Eigen/CholmodSupport>
#include <Eigen/SparseCore>
#include <memory>
#include <stdexcept>
#include <vector>

namespace sspq {

struct NotPositiveDefiniteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// 2.5e8 entries of L are 2 GB; 1e11 operations are 20 to 60 s of one core on OpenBLAS.
// Measured predictions (entries, operations): the self-support check of the 200k-face dome
// 1.9e7 and 5.4e9, of the 200k-face L-shape 2.1e7 and 7.2e9; a fan of 10,000 triangles round
// one vertex 5e7 and 3.3e11 (its 10,000 bars meet at the apex: a dense block).
inline constexpr double kMaxFactorEntries = 2.5e8;
inline constexpr double kMaxFactorFlops = 1e11;

class SparseCholesky {
 public:
  SparseCholesky(int n, const int* col_start, const int* row, const double* value);
  void refactor(int n, const int* col_start, const int* row, const double* value);
  int size() const { return n_; }
  // CHOLMOD's prediction for the chosen ordering: entries of L and floating-point operations.
  double factor_entries() const { return factor_entries_; }
  double factor_flops() const { return factor_flops_; }
  Eigen::MatrixXd solve(const Eigen::Ref<const Eigen::MatrixXd>& B) const;

 private:
  // The lower triangle of the matrix of values `value` on the stored pattern.
  Eigen::SparseMatrix<double> lower_triangle(const double* value) const;
  void factorize(const Eigen::SparseMatrix<double>& A);

  int n_;
  double factor_entries_ = 0.0, factor_flops_ = 0.0;
  std::vector<int> col_start_, row_;  // the pattern, checked by refactor
  // CHOLMOD's state is not movable; the pointer keeps the object movable for the bindings.
  std::unique_ptr<Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower>> solver_;
};

}  // namespace sspq
