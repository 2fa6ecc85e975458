// Bicgstab (sph/solver/Bicgstab.hpp): solves a non-symmetric system to its tolerance in the same number of
// iterations as Eigen's BiCGSTAB, gives the same bits on 1 and 2 threads, and reports non-convergence when the
// iteration limit is too small (the control).
#include "sph/solver/Bicgstab.hpp"
#include "sph/solver/PressurePreconditioner.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <cstring>
#include <gtest/gtest.h>
#include <omp.h>

using namespace sph;

namespace {

// Convection-diffusion on an m x m grid (5-point, upwinded convection): non-symmetric, positive diagonal.
PpeMatrix convectionDiffusion(int m) {
  std::vector<Eigen::Triplet<double>> t;
  auto id = [m](int i, int j) { return i * m + j; };
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) {
      t.emplace_back(id(i, j), id(i, j), 4.5);
      if (i > 0) t.emplace_back(id(i, j), id(i - 1, j), -1.5);
      if (i + 1 < m) t.emplace_back(id(i, j), id(i + 1, j), -1.0);
      if (j > 0) t.emplace_back(id(i, j), id(i, j - 1), -1.0);
      if (j + 1 < m) t.emplace_back(id(i, j), id(i, j + 1), -0.8);
    }
  PpeMatrix A(m * m, m * m);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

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

} // namespace

TEST(Bicgstab, ConvergesToItsToleranceLikeEigens) {
  const PpeMatrix A = convectionDiffusion(60);
  const Eigen::VectorXd b = rightHandSide(A.rows());
  auto pre = makePressurePreconditioner("ilu0", 0);
  pre->compute(A);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(A.rows());
  const BicgstabResult r = bicgstab(MatrixOperator{A}, b, x, *pre, 500, 1e-8);
  EXPECT_TRUE(r.converged);
  EXPECT_LE(r.relativeResidual, 1e-8);
  EXPECT_LT((A * x - b).norm() / b.norm(), 1e-7); // the true residual, not only the recursive one
  Eigen::VectorXd xe = Eigen::VectorXd::Zero(A.rows());
  Eigen::Index iters = 500;
  double tol = 1e-8;
  Eigen::internal::bicgstab(A, b, xe, *pre, iters, tol);
  EXPECT_NEAR(r.iterations, int(iters), 1) << "Eigen's BiCGSTAB took " << iters;
}

TEST(Bicgstab, SameBitsOnOneAndTwoThreads) {
  const PpeMatrix A = convectionDiffusion(70); // 4900 unknowns: more than one summation block
  const Eigen::VectorXd b = rightHandSide(A.rows());
  auto pre = makePressurePreconditioner("ilu0", 0);
  pre->compute(A);
  const int before = omp_get_max_threads();
  std::vector<Eigen::VectorXd> solutions;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(A.rows());
    bicgstab(MatrixOperator{A}, b, x, *pre, 500, 1e-10);
    solutions.push_back(x);
  }
  omp_set_num_threads(before);
  EXPECT_EQ(0, std::memcmp(solutions[0].data(), solutions[1].data(), sizeof(double) * size_t(A.rows())));
}

TEST(Bicgstab, ReportsNonConvergenceAtTheIterationLimit) {
  const PpeMatrix A = convectionDiffusion(60);
  const Eigen::VectorXd b = rightHandSide(A.rows());
  auto pre = makePressurePreconditioner("ilu0", 0);
  pre->compute(A);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(A.rows());
  const BicgstabResult r = bicgstab(MatrixOperator{A}, b, x, *pre, 2, 1e-12);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.iterations, 2);
  EXPECT_GT(r.relativeResidual, 1e-12);
}
