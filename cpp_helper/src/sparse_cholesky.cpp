#include "sparse_cholesky.h"

#include <cmath>
#include <string>

namespace sspq {

SparseCholesky::SparseCholesky(int n, const int* col_start, const int* row, const double* value)
    : n_(n),
      solver_(std::make_unique<
              Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower>>()) {
  if (n <= 0) throw std::invalid_argument("sparse Cholesky: the matrix is empty");
  if (col_start[0] != 0) throw std::invalid_argument("sparse Cholesky: column offsets must start at 0");
  std::vector<Eigen::Triplet<double>> lower;
  lower.reserve(static_cast<size_t>(col_start[n]));
  for (int c = 0; c < n; ++c) {
    if (col_start[c + 1] < col_start[c])
      throw std::invalid_argument("sparse Cholesky: column offsets must not decrease");
    for (int k = col_start[c]; k < col_start[c + 1]; ++k) {
      if (row[k] < 0 || row[k] >= n)
        throw std::invalid_argument("sparse Cholesky: row index " + std::to_string(row[k]) +
                                    " out of range 0.." + std::to_string(n - 1));
      if (!std::isfinite(value[k]))
        throw std::invalid_argument("sparse Cholesky: the matrix has a NaN or infinite entry");
      if (row[k] >= c) lower.emplace_back(row[k], c, value[k]);
    }
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(lower.begin(), lower.end());
  solver_->cholmod().print = 0;  // failures are reported by exception, not on stderr
  solver_->compute(A);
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
