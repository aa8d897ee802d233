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
// Throws std::invalid_argument for malformed input, NotPositiveDefiniteError when CHOLMOD
// finds the matrix not positive definite (a singular or indefinite system).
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

class SparseCholesky {
 public:
  SparseCholesky(int n, const int* col_start, const int* row, const double* value);
  void refactor(int n, const int* col_start, const int* row, const double* value);
  int size() const { return n_; }
  Eigen::MatrixXd solve(const Eigen::Ref<const Eigen::MatrixXd>& B) const;

 private:
  // The lower triangle of the matrix of values `value` on the stored pattern.
  Eigen::SparseMatrix<double> lower_triangle(const double* value) const;
  void factorize(const Eigen::SparseMatrix<double>& A);

  int n_;
  std::vector<int> col_start_, row_;  // the pattern, checked by refactor
  // CHOLMOD's state is not movable; the pointer keeps the object movable for the bindings.
  std::unique_ptr<Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower>> solver_;
};

}  // namespace sspq
