// ParallelVCycle: one V(1,1)-cycle of algebraic multigrid on a given hierarchy, threaded with OpenMP and
// bit-identical for every thread count.
//
// The hierarchy (coarse matrices A_1..A_L, interpolations P_0..P_{L-1}) comes from a set-up elsewhere (amg:
// hypre BoomerAMG's, BoomerAmgPreconditioner.cpp); the finest matrix A_0 is the caller's, renewed at every step
// (setFinest). hypre's own V-cycle runs on one thread in Debian's build (no OpenMP), and at 1e6 particles it was
// half of a 2-thread ISPH step (sphBench isph: 2-thread speedup 1.41 of the whole step).
//
// Per level l < L, starting from x = 0:
//   pre-smoothing    one forward hybrid Gauss-Seidel sweep on A_l x = f,
//   restriction      f_{l+1} = P_l^T (f - A_l x)  (two partial sums over the halves of the rows, added in order),
//   coarse solve     the cycle on level l+1 (on the coarsest level a dense LU, as hypre's Gaussian elimination),
//   prolongation     x += P_l x_{l+1},
//   post-smoothing   one backward sweep.
// This is the cycle hypre runs with relax types 13 / 14 / 9 (l1-Gauss-Seidel down, backward up, direct coarsest).
//
// Hybrid Gauss-Seidel (Baker, Falgout, Kolev & Yang, SIAM J. Sci. Comput. 33 (2011) 2864, "l1-smoothers"): the
// rows are split into two fixed halves, [0, n/2) and [n/2, n). Inside a half the sweep is Gauss-Seidel; the other
// half's unknowns are read as they were before the sweep; the diagonal is replaced by the l1 row norm
//   l1_i = a_ii + sum_{j in the other half} |a_ij|,
// which keeps the smoother convergent for the M-matrix-like PPE. The halves do not depend on the thread count, so
// one thread (both halves in turn) and two threads (one half each) give the same bits.
#pragma once
#include "sph/core/Types.hpp"

#include <Eigen/Dense>
#include <Eigen/Sparse>

#include <vector>

namespace sph {

class ParallelVCycle {
public:
  using Matrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;

  // coarse[k] = A_{k+1}, interpolation[k] = P_k (rows of level k, columns of level k+1); coarse.size() ==
  // interpolation.size(). With no coarse level the finest matrix is solved directly (coarsestDense).
  ParallelVCycle(std::vector<Matrix> coarse, std::vector<Matrix> interpolation, const Eigen::MatrixXd& coarsestDense);

  // The finest matrix of the coming cycles (kept by reference: it must outlive them).
  void setFinest(const Matrix& A0);
  void releaseFinest() { finest_ = nullptr; }
  bool hasFinest() const { return finest_ != nullptr; }

  Eigen::VectorXd apply(const Eigen::VectorXd& f) const; // x ~ A_0^{-1} f: one cycle from x = 0

  int levels() const { return int(coarse_.size()) + 1; }
  Eigen::Index finestRows() const { return interpolation_.empty() ? coarsest_.rows() : interpolation_[0].rows(); }

private:
  struct Smoother {            // a level's l1 row norms and the split
    Eigen::VectorXd inverseL1; // 1 / l1_i
    Eigen::Index half = 0;
  };
  static Smoother makeSmoother(const Matrix& A);
  static void sweep(const Matrix& A, const Smoother& s, const Eigen::VectorXd& f, Eigen::VectorXd& x,
                    Eigen::VectorXd& copy, bool forward);
  void cycle(int level, const Eigen::VectorXd& f, Eigen::VectorXd& x) const;
  const Matrix& matrix(int level) const { return level == 0 ? *finest_ : coarse_[size_t(level) - 1]; }

  std::vector<Matrix> coarse_, interpolation_;
  std::vector<Smoother> smoother_;                           // per level; [0] renewed by setFinest
  Eigen::PartialPivLU<Eigen::MatrixXd> coarsest_;
  const Matrix* finest_ = nullptr;
  mutable std::vector<Eigen::VectorXd> residual_, copy_, coarseF_, coarseX_; // per level work vectors
};

} // namespace sph
