// Pressure preconditioners (ilu0, ilut, amg, twoLevel, auto): each makes BiCGSTAB converge on a 2D Poisson matrix
// (5-point, Dirichlet, positive diagonal as IsphSolver assembles it) in far fewer iterations than no preconditioner,
// amg's count stays nearly flat under refinement while ilut's grows, twoLevel's coarse correction makes its count
// grow more slowly than that of ilu0 alone (and it keeps converging on the singular Neumann matrix the PPE is), ILU(0) is the exact LU where LU has no fill
// (two decoupled non-symmetric tridiagonal blocks) and only approximate where it has (the 2D matrix, the
// control), and "auto" picks by size.
#include "sph/linalg/PressurePreconditioner.hpp"

#include "../support/GridMatrix.hpp"
#include "../support/UserErrorOf.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>

using namespace sph;

namespace {

PpeMatrix poisson2d(int m) { return test::gridMatrix(m); }

struct Identity final : PressurePreconditioner {
  void compute(const PpeMatrix&) override {}
  Eigen::VectorXd apply(const Eigen::VectorXd& r) const override { return r; }
  std::string name() const override { return "identity"; }
};

// BiCGSTAB iterations to 1e-8 on A x = 1 with the preconditioner as it is
int bicgstabIterations(const PpeMatrix& A, const PressurePreconditioner& pre) {
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(A.rows());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(A.rows());
  Eigen::Index iters = 5000;
  double tol = 1e-8;
  EXPECT_TRUE(Eigen::internal::bicgstab(A, b, x, pre, iters, tol));
  EXPECT_LT((A * x - b).norm() / b.norm(), 1e-7);
  return int(iters);
}

int iterationsWith(PressurePreconditioner& pre, int m) {
  const PpeMatrix A = poisson2d(m);
  pre.compute(A);
  return bicgstabIterations(A, pre);
}

} // namespace

TEST(PressurePreconditioner, EachConvergesMuchFasterThanNone) {
  Identity none;
  const int plain = iterationsWith(none, 64);
  // ILU(0) improves the 5-point Poisson condition number only by a constant factor (measured: 41 vs 85
  // iterations at 64 x 64); ILUT and AMG by much more.
  for (const auto& [name, factor] :
       {std::pair{"ilu0", 1.5}, std::pair{"ilut", 3.0}, std::pair{"amg", 3.0}, std::pair{"amgStandard", 3.0}, std::pair{"twoLevel", 2.0}}) {
    auto pre = makePressurePreconditioner(name, 0);
    EXPECT_EQ(pre->name(), name);
    EXPECT_LT(factor * iterationsWith(*pre, 64), plain) << name << " vs " << plain << " unpreconditioned";
  }
}

TEST(PressurePreconditioner, AmgIterationsStayNearlyFlatUnderRefinement) {
  auto amg = makePressurePreconditioner("amg", 0), ilut = makePressurePreconditioner("ilut", 0);
  const int amgCoarse = iterationsWith(*amg, 32), amgFine = iterationsWith(*amg, 128);
  const int ilutCoarse = iterationsWith(*ilut, 32), ilutFine = iterationsWith(*ilut, 128);
  EXPECT_LE(amgFine, amgCoarse + 3) << amgCoarse << " -> " << amgFine;
  EXPECT_GE(ilutFine, 2 * ilutCoarse) << ilutCoarse << " -> " << ilutFine; // control: ilut grows ~ with m
}

// The same matrix with the diagonal first in every row (hypre's layout).
PpeMatrix diagonalFirst(const PpeMatrix& A) {
  PpeMatrix D = A;
  for (Index i = 0; i < D.rows(); ++i) {
    int* col = D.innerIndexPtr() + D.outerIndexPtr()[i];
    double* val = D.valuePtr() + D.outerIndexPtr()[i];
    for (int k = D.outerIndexPtr()[i + 1] - D.outerIndexPtr()[i] - 1; k > 0; --k)
      if (col[k] == i) { std::swap(col[k], col[k - 1]); std::swap(val[k], val[k - 1]); }
  }
  return D;
}

// amg is set up on one step's matrix and then smooths its finest level with the matrix of each later step
// (useMatrix), in either row layout; between the steps' solves it holds no matrix (releaseMatrix).
TEST(PressurePreconditioner, AmgTakesEachStepsMatrixInEitherRowLayout) {
  const PpeMatrix A = poisson2d(48), Af = diagonalFirst(A);
  ASSERT_EQ(Af.innerIndexPtr()[Af.outerIndexPtr()[100]], 100);
  ASSERT_LT((Eigen::MatrixXd(A) - Eigen::MatrixXd(Af)).norm(), 1e-300); // the same matrix
  auto columnOrder = makePressurePreconditioner("amg", 0), hypreOrder = makePressurePreconditioner("amg", 0);
  columnOrder->compute(A);
  hypreOrder->compute(Af);
  const int itersColumn = bicgstabIterations(A, *columnOrder), itersHypre = bicgstabIterations(Af, *hypreOrder);
  EXPECT_LE(std::abs(itersColumn - itersHypre), 1) << itersColumn << " against " << itersHypre;
  // a later step: a nearby matrix with another pattern, as the particles move (diagonal couplings added, as an
  // M-matrix: negative off-diagonals, the diagonal raised by as much)
  std::vector<Eigen::Triplet<double>> t;
  const int m = 48;
  for (Index i = 0; i < A.rows(); ++i) {
    for (PpeMatrix::InnerIterator it(A, i); it; ++it) t.emplace_back(int(i), int(it.col()), it.value());
    for (const int j : {int(i) - m - 1, int(i) + m + 1})
      if (j >= 0 && j < A.rows()) {
        t.emplace_back(int(i), j, -0.2);
        t.emplace_back(int(i), int(i), 0.2);
      }
  }
  PpeMatrix B(A.rows(), A.cols());
  B.setFromTriplets(t.begin(), t.end());
  ASSERT_GT(B.nonZeros(), A.nonZeros());
  const PpeMatrix Bf = diagonalFirst(B);
  for (auto* pre : {columnOrder.get(), hypreOrder.get()}) {
    pre->releaseMatrix();
    EXPECT_ANY_THROW(pre->apply(Eigen::VectorXd::Ones(A.rows()))); // no matrix between the steps
    pre->useMatrix(pre == columnOrder.get() ? B : Bf);
    Identity none;
    const int plain = bicgstabIterations(B, none);
    EXPECT_LT(3 * bicgstabIterations(pre == columnOrder.get() ? B : Bf, *pre), plain);
  }
}

// amg's V-cycle (ParallelVCycle) splits every level's rows into two fixed halves, so one and two threads give the
// same bits. 100 x 100 unknowns: above the size (4,000 rows) from which the finest level's sweeps use two threads.
TEST(PressurePreconditioner, AmgCycleIsBitIdenticalOnOneAndTwoThreads) {
  const PpeMatrix A = poisson2d(100);
  Eigen::VectorXd r(A.rows());
  for (Index k = 0; k < r.size(); ++k) r[k] = std::sin(0.37 * double(k)) + 0.5;
  const int saved = omp_get_max_threads();
  std::vector<Eigen::VectorXd> z;
  for (const int threads : {1, 2}) {
    omp_set_num_threads(threads);
    auto amg = makePressurePreconditioner("amg", 0);
    amg->compute(A);
    z.push_back(amg->apply(r));
  }
  omp_set_num_threads(saved);
  ASSERT_EQ(z[0].size(), z[1].size());
  EXPECT_EQ(0, std::memcmp(z[0].data(), z[1].data(), sizeof(double) * size_t(z[0].size())));
  // and a convergent multigrid: ten cycles as a stationary iteration, x += M (r - A x), cut the residual (measured:
  // to 0.046 of its start; one cycle, HMIS with aggressive coarsening and one sweep each way, is a preconditioner)
  auto amg = makePressurePreconditioner("amg", 0);
  amg->compute(A);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(A.rows());
  for (int k = 0; k < 10; ++k) x += amg->apply(r - A * x);
  EXPECT_LT((r - A * x).norm(), 0.1 * r.norm());
}

TEST(PressurePreconditioner, TwoLevelGrowsMoreSlowlyThanIluZeroUnderRefinement) {
  auto two = makePressurePreconditioner("twoLevel", 0), ilu = makePressurePreconditioner("ilu0", 0);
  const int twoCoarse = iterationsWith(*two, 32), twoFine = iterationsWith(*two, 128);
  const int iluCoarse = iterationsWith(*ilu, 32), iluFine = iterationsWith(*ilu, 128);
  // measured: twoLevel 18 -> 22, ilu0 25 -> 77
  EXPECT_LT(twoFine, iluFine);
  EXPECT_LT(double(twoFine) / twoCoarse, 0.75 * double(iluFine) / iluCoarse)
      << "twoLevel " << twoCoarse << " -> " << twoFine << ", ilu0 " << iluCoarse << " -> " << iluFine;
}

TEST(PressurePreconditioner, TwoLevelConvergesOnTheSingularNeumannMatrix) {
  // Rows summing to zero, as the PPE's: constants are the null space, and so they are of the coarse matrix (which
  // the preconditioner pins; without that its factorisation fails). The right-hand side is made compatible.
  PpeMatrix A = poisson2d(48);
  for (Index i = 0; i < A.rows(); ++i) {
    double off = 0;
    for (PpeMatrix::InnerIterator it(A, i); it; ++it)
      if (it.col() != i) off += it.value();
    A.coeffRef(i, i) = -off;
  }
  Eigen::VectorXd b(A.rows());
  for (Index k = 0; k < b.size(); ++k) b[k] = std::sin(0.37 * double(k));
  b.array() -= b.mean();
  auto two = makePressurePreconditioner("twoLevel", 0);
  two->compute(A);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(A.rows());
  Eigen::Index iters = 2000;
  double tol = 1e-8;
  Eigen::internal::bicgstab(A, b, x, *two, iters, tol);
  EXPECT_LT((A * x - b).norm() / b.norm(), 1e-7) << iters << " iterations";
  EXPECT_TRUE(x.allFinite());
}

TEST(PressurePreconditioner, IluZeroIsTheExactLuWithoutFillAndApproximateWithFill) {
  // Two decoupled non-symmetric tridiagonal blocks (rows 0..24, 25..49): no separator rows, and the LU factors
  // keep the pattern, so ILU(0) is the exact LU, up to the single precision in which the solves read the factors
  // (float epsilon 6e-8; measured 1.4e-8 relative).
  const int n = 50;
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, 3.0 + 0.01 * i);
    if (i > 0 && i != n / 2) t.emplace_back(i, i - 1, -1.0 - 0.02 * i);
    if (i + 1 < n && i + 1 != n / 2) t.emplace_back(i, i + 1, -0.5);
  }
  PpeMatrix T(n, n);
  T.setFromTriplets(t.begin(), t.end());
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x[i] = std::sin(0.3 * i) + 0.1 * i;
  auto ilu = makePressurePreconditioner("ilu0", 0);
  ilu->compute(T);
  EXPECT_LT((ilu->apply(T * x) - x).norm(), 1e-6 * x.norm());
  const PpeMatrix A = poisson2d(12); // control: 2D elimination fills in, so ILU(0) is not exact
  Eigen::VectorXd y = Eigen::VectorXd::LinSpaced(A.rows(), 0.0, 1.0);
  ilu->compute(A);
  EXPECT_GT((ilu->apply(A * y) - y).norm(), 1e-3 * y.norm());
}

TEST(PressurePreconditioner, AutoChoosesBySizeAndUnknownNamesAreRefused) {
  EXPECT_EQ(resolvePressurePreconditioner("auto", 11236), "ilu0");
  EXPECT_EQ(resolvePressurePreconditioner("auto", 100000), "amg");
  EXPECT_EQ(resolvePressurePreconditioner("auto", 100000, 3), "ilu0"); // 3D: ilu0 up to 2e5
  EXPECT_EQ(resolvePressurePreconditioner("auto", 300000, 3), "amg");
  EXPECT_EQ(resolvePressurePreconditioner("ilut", 1000000), "ilut");
  EXPECT_NE(test::userErrorOf([] { makePressurePreconditioner("ilu1", 10); }).find("valid: auto, ilu0, ilut, amg"),
            std::string::npos);
}
