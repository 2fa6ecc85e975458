// The PPE's Krylov solvers on a non-symmetric system.
// Bicgstab (sph/linalg/Bicgstab.hpp): reaches its tolerance in the same number of iterations as Eigen's BiCGSTAB,
// gives the same bits on 1 and 2 threads, and reports non-convergence when the iteration limit is too small.
// Gmres (sph/linalg/Gmres.hpp): reaches its tolerance (true residual), also through restarts; unrestarted, it needs
// no more products with A than BiCGSTAB (two per iteration) for the same tolerance, since it minimises the
// residual over the space BiCGSTAB's iterate lies in; same bits on 1 and 2 threads; reports the iteration limit.
#include "sph/linalg/Bicgstab.hpp"
#include "sph/linalg/Gmres.hpp"
#include "sph/linalg/PressurePreconditioner.hpp"

#include "../support/GridMatrix.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <cstring>
#include <gtest/gtest.h>
#include <omp.h>

using namespace sph;

namespace {

// Convection-diffusion on an m x m grid (5-point, upwinded convection): non-symmetric, positive diagonal.
PpeMatrix convectionDiffusion(int m) { return test::gridMatrix(m, {4.5, -1.5, -1.0, -1.0, -0.8}); }

struct MatrixOperator {
  const PpeMatrix& A;
  Index rows() const { return A.rows(); }
  void apply(const Eigen::VectorXd& x, Eigen::VectorXd& y) const { y = A * x; }
};

Eigen::VectorXd rightHandSide(Index n) {
  Eigen::VectorXd b(n);
  for (Index k = 0; k < n; ++k) b[k] = std::sin(0.37 * double(k)) + 0.5;
  return b;
}

// The system A x = b of an m x m convection-diffusion grid, with an ilu0 preconditioner computed on A.
struct Problem {
  explicit Problem(int m) : A(convectionDiffusion(m)), b(rightHandSide(A.rows())), pre(makePressurePreconditioner("ilu0", 0)) {
    pre->compute(A);
  }
  BicgstabResult solve(Eigen::VectorXd& x, int maxIterations, double tolerance) const {
    x = Eigen::VectorXd::Zero(A.rows());
    return bicgstab(MatrixOperator{A}, b, x, *pre, maxIterations, tolerance);
  }
  BicgstabResult solveGmres(Eigen::VectorXd& x, int maxIterations, double tolerance, int restart) const {
    x = Eigen::VectorXd::Zero(A.rows());
    return gmres(MatrixOperator{A}, b, x, *pre, maxIterations, tolerance, restart);
  }
  double trueResidual(const Eigen::VectorXd& x) const { return (A * x - b).norm() / b.norm(); }
  PpeMatrix A;
  Eigen::VectorXd b;
  std::unique_ptr<PressurePreconditioner> pre;
};

} // namespace

TEST(Bicgstab, ConvergesToItsToleranceLikeEigens) {
  const Problem P(60);
  Eigen::VectorXd x;
  const BicgstabResult r = P.solve(x, 500, 1e-8);
  EXPECT_TRUE(r.converged);
  EXPECT_LE(r.relativeResidual, 1e-8);
  EXPECT_LT(P.trueResidual(x), 1e-7); // the true residual, not only the recursive one
  Eigen::VectorXd xe = Eigen::VectorXd::Zero(P.A.rows());
  Eigen::Index iters = 500;
  double tol = 1e-8;
  Eigen::internal::bicgstab(P.A, P.b, xe, *P.pre, iters, tol);
  EXPECT_NEAR(r.iterations, int(iters), 1) << "Eigen's BiCGSTAB took " << iters;
}

TEST(Bicgstab, SameBitsOnOneAndTwoThreads) {
  const Problem P(70); // 4900 unknowns: more than one summation block
  const int before = omp_get_max_threads();
  std::vector<Eigen::VectorXd> solutions(2);
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    P.solve(solutions[size_t(threads - 1)], 500, 1e-10);
  }
  omp_set_num_threads(before);
  EXPECT_EQ(0, std::memcmp(solutions[0].data(), solutions[1].data(), sizeof(double) * size_t(P.A.rows())));
}

TEST(Bicgstab, ReportsNonConvergenceAtTheIterationLimit) {
  const Problem P(60);
  Eigen::VectorXd x;
  const BicgstabResult r = P.solve(x, 2, 1e-12);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.iterations, 2);
  EXPECT_GT(r.relativeResidual, 1e-12);
}

TEST(Gmres, ReachesItsToleranceWithAndWithoutRestarts) {
  const Problem P(60);
  for (int restart : {200, 8}) { // 8: the tolerance needs several cycles
    Eigen::VectorXd x;
    const BicgstabResult r = P.solveGmres(x, 2000, 1e-8, restart);
    EXPECT_TRUE(r.converged) << "restart " << restart;
    EXPECT_LE(r.relativeResidual, 1e-8);
    EXPECT_LT(P.trueResidual(x), 2e-8) << "restart " << restart;
    if (restart == 8) EXPECT_GT(r.iterations, 8);
  }
}

TEST(Gmres, NeedsNoMoreProductsThanBicgstab) {
  const Problem P(60);
  for (double tol : {1e-2, 1e-6}) {
    Eigen::VectorXd xb, xg;
    const BicgstabResult rb = P.solve(xb, 500, tol);
    const BicgstabResult rg = P.solveGmres(xg, 1000, tol, 1000);
    ASSERT_TRUE(rb.converged && rg.converged);
    EXPECT_LE(rg.iterations, 2 * rb.iterations) << "tolerance " << tol;
    EXPECT_LT(P.trueResidual(xg), 1.01 * tol);
  }
}

TEST(Gmres, SameBitsOnOneAndTwoThreads) {
  const Problem P(70);
  const int before = omp_get_max_threads();
  std::vector<Eigen::VectorXd> solutions(2);
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    P.solveGmres(solutions[size_t(threads - 1)], 500, 1e-10, 20);
  }
  omp_set_num_threads(before);
  EXPECT_EQ(0, std::memcmp(solutions[0].data(), solutions[1].data(), sizeof(double) * size_t(P.A.rows())));
}

TEST(Gmres, ReportsNonConvergenceAtTheIterationLimit) {
  const Problem P(60);
  Eigen::VectorXd x;
  const BicgstabResult r = P.solveGmres(x, 3, 1e-12, 30);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.iterations, 3);
  EXPECT_GT(r.relativeResidual, 1e-12);
  EXPECT_NEAR(r.relativeResidual, P.trueResidual(x), 1e-10); // the estimate is the residual of the returned x
}
