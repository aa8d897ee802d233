#include "sparse_cholesky.h"

#include "mesh_error.h"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <string>

namespace sspq {

SparseCholesky::SparseCholesky(int n, const int* col_start, const int* row, const double* value)
    : n_(n),
      solver_(std::make_unique<
              Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower>>()) {
  if (n <= 0) throw std::invalid_argument("sparse Cholesky: the matrix is empty");
  if (col_start[0] != 0) throw std::invalid_argument("sparse Cholesky: column offsets must start at 0");
  for (int c = 0; c < n; ++c) {
    if (col_start[c + 1] < col_start[c])
      throw std::invalid_argument("sparse Cholesky: column offsets must not decrease");
    for (int k = col_start[c]; k < col_start[c + 1]; ++k)
      if (row[k] < 0 || row[k] >= n)
        throw std::invalid_argument("sparse Cholesky: row index " + std::to_string(row[k]) +
                                    " out of range 0.." + std::to_string(n - 1));
  }
  col_start_.assign(col_start, col_start + n + 1);
  row_.assign(row, row + col_start[n]);
  const Eigen::SparseMatrix<double> A = lower_triangle(value);
  solver_->cholmod().print = 0;  // failures are reported by exception, not on stderr
  solver_->analyzePattern(A);
  factor_entries_ = solver_->cholmod().lnz;
  factor_flops_ = solver_->cholmod().fl;
  if (factor_entries_ > kMaxFactorEntries || factor_flops_ > kMaxFactorFlops) {
    char message[256];
    std::snprintf(message, sizeof message,
                  "sparse Cholesky: the factor of this %d x %d system would have %.3g entries "
                  "and take %.3g operations (limits %.3g and %.3g)",
                  n, n, factor_entries_, factor_flops_, kMaxFactorEntries, kMaxFactorFlops);
    throw ResourceLimitError(message);
  }
  factorize(A);
}

void SparseCholesky::refactor(int n, const int* col_start, const int* row, const double* value) {
  if (n != n_ || !std::equal(col_start_.begin(), col_start_.end(), col_start) ||
      !std::equal(row_.begin(), row_.end(), row))
    throw std::invalid_argument("sparse Cholesky: refactor needs the matrix's own pattern");
  factorize(lower_triangle(value));
}

Eigen::SparseMatrix<double> SparseCholesky::lower_triangle(const double* value) const {
  std::vector<Eigen::Triplet<double>> lower;
  lower.reserve(row_.size());
  for (int c = 0; c < n_; ++c)
    for (int k = col_start_[c]; k < col_start_[c + 1]; ++k) {
      if (!std::isfinite(value[k]))
        throw std::invalid_argument("sparse Cholesky: the matrix has a NaN or infinite entry");
      if (row_[k] >= c) lower.emplace_back(row_[k], c, value[k]);
    }
  Eigen::SparseMatrix<double> A(n_, n_);
  A.setFromTriplets(lower.begin(), lower.end());
  return A;
}

void SparseCholesky::factorize(const Eigen::SparseMatrix<double>& A) {
  solver_->factorize(A);
  if (solver_->info() != Eigen::Success)
    throw NotPositiveDefiniteError(
        "sparse Cholesky: the matrix is not positive definite (a singular system)");
}

Eigen::MatrixXd SparseCholesky::solve(const Eigen::Ref<const Eigen::MatrixXd>& B) const {
  if (B.rows() != n_)
    throw std::invalid_argument("sparse Cholesky: the right-hand side has " +
                                std::to_string(B.rows()) + " rows, the matrix " +
                                std::to_string(n_));
  Eigen::MatrixXd X = solver_->solve(Eigen::MatrixXd(B));
  if (solver_->info() != Eigen::Success)
    throw NotPositiveDefiniteError("sparse Cholesky: the solve failed");
  return X;
}

}  // namespace sspq
