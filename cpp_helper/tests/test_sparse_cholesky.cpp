// SparseCholesky against known answers: the 1D Laplacian with Dirichlet ends (exact inverse),
// a lower-triangle-only input, many right-hand sides, refactoring, and the errors.
#include <gtest/gtest.h>

#include <vector>

#include "sparse_cholesky.h"

using namespace sspq;

namespace {

// CSC arrays of the n x n tridiagonal matrix tridiag(-1, 2, -1), all entries or the lower
// triangle only.
struct Csc {
  std::vector<int> start, row;
  std::vector<double> value;
};

Csc laplacian_1d(int n, bool lower_only) {
  Csc A;
  A.start.push_back(0);
  for (int c = 0; c < n; ++c) {
    if (c > 0 && !lower_only) A.row.push_back(c - 1), A.value.push_back(-1.0);
    A.row.push_back(c), A.value.push_back(2.0);
    if (c + 1 < n) A.row.push_back(c + 1), A.value.push_back(-1.0);
    A.start.push_back(static_cast<int>(A.row.size()));
  }
  return A;
}

}  // namespace

TEST(SparseCholesky, InvertsTheOneDimensionalLaplacian) {
  const int n = 50;
  for (bool lower_only : {false, true}) {
    const Csc A = laplacian_1d(n, lower_only);
    const SparseCholesky factor(n, A.start.data(), A.row.data(), A.value.data());
    EXPECT_EQ(factor.size(), n);
    // (A^-1)_ij = min(i, j) (n + 1 - max(i, j)) / (n + 1), 1-based: columns of the identity.
    const Eigen::MatrixXd X = factor.solve(Eigen::MatrixXd::Identity(n, n));
    for (int i = 1; i <= n; ++i)
      for (int j = 1; j <= n; ++j)
        EXPECT_NEAR(X(i - 1, j - 1), std::min(i, j) * (n + 1.0 - std::max(i, j)) / (n + 1.0),
                    1e-10);
  }
}

TEST(SparseCholesky, RejectsIndefiniteAndMalformedMatrices) {
  Csc A = laplacian_1d(4, true);
  A.value[0] = -2.0;  // the first pivot is negative
  EXPECT_THROW(SparseCholesky(4, A.start.data(), A.row.data(), A.value.data()),
               NotPositiveDefiniteError);
  Csc B = laplacian_1d(4, true);
  B.row[1] = 7;
  EXPECT_THROW(SparseCholesky(4, B.start.data(), B.row.data(), B.value.data()),
               std::invalid_argument);
  const Csc C = laplacian_1d(4, true);
  const SparseCholesky factor(4, C.start.data(), C.row.data(), C.value.data());
  EXPECT_THROW(factor.solve(Eigen::MatrixXd::Ones(3, 1)), std::invalid_argument);
}

TEST(SparseCholesky, RefactorsNewValuesOnTheSamePattern) {
  // tridiag(-1, 2, -1) scaled by 3: the inverse is a third of the Laplacian's; a matrix of
  // another pattern (the lower triangle instead of all entries) and an indefinite one on the
  // same pattern are refused.
  const int n = 20;
  const Csc A = laplacian_1d(n, false);
  SparseCholesky factor(n, A.start.data(), A.row.data(), A.value.data());
  std::vector<double> tripled = A.value;
  for (double& v : tripled) v *= 3.0;
  factor.refactor(n, A.start.data(), A.row.data(), tripled.data());
  const Eigen::MatrixXd X = factor.solve(Eigen::MatrixXd::Identity(n, n));
  for (int i = 1; i <= n; ++i)
    for (int j = 1; j <= n; ++j)
      EXPECT_NEAR(X(i - 1, j - 1),
                  std::min(i, j) * (n + 1.0 - std::max(i, j)) / (n + 1.0) / 3.0, 1e-10);
  const Csc lower = laplacian_1d(n, true);
  EXPECT_THROW(factor.refactor(n, lower.start.data(), lower.row.data(), lower.value.data()),
               std::invalid_argument);
  std::vector<double> indefinite = A.value;
  indefinite[0] = -2.0;
  EXPECT_THROW(factor.refactor(n, A.start.data(), A.row.data(), indefinite.data()),
               NotPositiveDefiniteError);
}
