// HermitianMultigrid: solves A x = b for a sparse Hermitian positive definite A of the kind
// a connection Laplacian is (off-diagonal entries -w exp(i phi), diagonal at least the sum
// of their magnitudes), by conjugate gradients preconditioned with an aggregation
// multigrid V-cycle.
//
// Why not a sparse Cholesky alone: with the reference BLAS Debian installs, CHOLMOD needs
// 2.4 to 3.4 s to factor the 200k-face cross-field system (fill of a 2D mesh), and plain
// conjugate gradients 1100 to 2900 iterations; the target is about 1 s.
// Hierarchy: pairs of nodes joined by their strongest connection |A_ij| / sqrt(A_ii A_jj)
// (greedy matching; a node left without a free neighbour joins its strongest neighbour's
// aggregate), twice per level, so that each coarse node stands for about four (halving per
// level makes the coarse levels cost as much as the fine one, their rows being fuller).
// The prolongation carries a phase per fine node, chosen so that conj(p_i) A_ij p_j =
// -|A_ij| along each matched connection: a coarse value is a cross stated in the frame of
// its first face and turned into each member's frame, so a smooth field stays smooth on the
// coarse levels (plain aggregation would average crosses given in unrelated frames).
// Coarse operators are Galerkin (P^H A P). Coarsening stops at coarse_size nodes, which
// CHOLMOD factors directly.
// V-cycle: one forward Gauss-Seidel sweep, the coarse correction scaled to minimise the
// energy along it (piecewise-constant aggregates make it too small), one backward sweep.
// The scaling makes the preconditioner slightly nonlinear, so the outer iteration is
// flexible (Polak-Ribiere) conjugate gradients. Measured on the 200k-face systems: 13 to 23
// iterations to a relative residual of 1e-3, about 30 ms each.
// Progress: compute reports per level (the share of the rows coarsened away), solve per
// iteration (how far the residual has come down to the tolerance, on a log scale).
// Throws InvalidMeshError when the coarse factorisation fails or the matrix is not square,
// Cancelled when the progress callback asks to stop.
#pragma once
#include <Eigen/SparseCore>
#include <complex>
#include <memory>
#include <vector>

#include "progress_callback.h"

namespace sspq {

using ComplexSparse = Eigen::SparseMatrix<std::complex<double>, Eigen::RowMajor>;

class HermitianMultigrid {
 public:
  HermitianMultigrid();
  ~HermitianMultigrid();

  // Builds the hierarchy of A (both triangles stored).
  void compute(const ComplexSparse& A, const Progress& progress = {}, int coarse_size = 3000);

  // Solves A x = b starting from x (in and out) to a relative residual |b - A x| / |b| below
  // `tolerance`; returns the number of iterations.
  int solve(const Eigen::VectorXcd& b, Eigen::VectorXcd& x, double tolerance = 1e-8,
            int max_iterations = 200, const Progress& progress = {}) const;

  // An approximation of the eigenvector of the smallest eigenvalue of A x = lambda M x,
  // M = diag(mass): inverse iteration on the coarsest level's Galerkin pair (P^H A P,
  // P^H M P), whose Cholesky factor makes it cheap, started from `start` restricted there,
  // and the result prolongated to the finest level. Smooth modes are what the coarse levels
  // represent well; a few fine inverse iterations finish it.
  Eigen::VectorXcd coarse_smallest_eigenvector(const Eigen::VectorXd& mass,
                                               const Eigen::VectorXcd& start) const;

  int level_count() const { return static_cast<int>(levels_.size()); }

 private:
  struct Level {
    explicit Level(ComplexSparse matrix);
    ComplexSparse A;
    Eigen::VectorXd diagonal, inverse_diagonal;
    std::vector<int> parent;              // node -> node of the next coarser level
    Eigen::VectorXcd phase;               // prolongation weight of each node
    // Work vectors of the V-cycle, kept so that it allocates nothing (large allocations
    // cost page faults on every cycle). Hence solve is not reentrant.
    mutable Eigen::VectorXcd b, x;
  };
  struct CoarseSolver;

  // Approximately solves levels_[l].A x = levels_[l].b into levels_[l].x.
  void v_cycle(size_t l) const;

  std::vector<Level> levels_;
  std::unique_ptr<CoarseSolver> coarse_;
};

}  // namespace sspq
