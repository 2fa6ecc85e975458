// Pressure preconditioners (ilut, amg, auto): both make BiCGSTAB converge on a 2D Poisson matrix (5-point,
// Dirichlet, positive diagonal as IsphSolver assembles it) in far fewer iterations than no preconditioner,
// amg's count stays nearly flat under refinement while ilut's grows, and "auto" picks by size.
#include "sph/solver/PressurePreconditioner.hpp"

#include "../support/UserErrorOf.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <gtest/gtest.h>

using namespace sph;

namespace {

PpeMatrix poisson2d(int m) {
  std::vector<Eigen::Triplet<double>> t;
  auto id = [m](int i, int j) { return i * m + j; };
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) {
      t.emplace_back(id(i, j), id(i, j), 4.0);
      if (i > 0) t.emplace_back(id(i, j), id(i - 1, j), -1.0);
      if (i + 1 < m) t.emplace_back(id(i, j), id(i + 1, j), -1.0);
      if (j > 0) t.emplace_back(id(i, j), id(i, j - 1), -1.0);
      if (j + 1 < m) t.emplace_back(id(i, j), id(i, j + 1), -1.0);
    }
  PpeMatrix A(m * m, m * m);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

struct Identity final : PressurePreconditioner {
  void compute(const PpeMatrix&) override {}
  Eigen::VectorXd apply(const Eigen::VectorXd& r) const override { return r; }
  std::string name() const override { return "identity"; }
};

int iterationsWith(PressurePreconditioner& pre, int m) {
  const PpeMatrix A = poisson2d(m);
  pre.compute(A);
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(A.rows());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(A.rows());
  Eigen::Index iters = 5000;
  double tol = 1e-8;
  EXPECT_TRUE(Eigen::internal::bicgstab(A, b, x, pre, iters, tol));
  EXPECT_LT((A * x - b).norm() / b.norm(), 1e-7);
  return int(iters);
}

} // namespace

TEST(PressurePreconditioner, BothConvergeMuchFasterThanNone) {
  Identity none;
  const int plain = iterationsWith(none, 64);
  for (const std::string name : {"ilut", "amg"}) {
    auto pre = makePressurePreconditioner(name, 0);
    EXPECT_EQ(pre->name(), name);
    EXPECT_LT(3 * iterationsWith(*pre, 64), plain) << name << " vs " << plain << " unpreconditioned";
  }
}

TEST(PressurePreconditioner, AmgIterationsStayNearlyFlatUnderRefinement) {
  auto amg = makePressurePreconditioner("amg", 0), ilut = makePressurePreconditioner("ilut", 0);
  const int amgCoarse = iterationsWith(*amg, 32), amgFine = iterationsWith(*amg, 128);
  const int ilutCoarse = iterationsWith(*ilut, 32), ilutFine = iterationsWith(*ilut, 128);
  EXPECT_LE(amgFine, amgCoarse + 3) << amgCoarse << " -> " << amgFine;
  EXPECT_GE(ilutFine, 2 * ilutCoarse) << ilutCoarse << " -> " << ilutFine; // control: ilut grows ~ with m
}

TEST(PressurePreconditioner, AutoChoosesBySizeAndUnknownNamesAreRefused) {
  EXPECT_EQ(resolvePressurePreconditioner("auto", 11236), "ilut");
  EXPECT_EQ(resolvePressurePreconditioner("auto", 100000), "amg");
  EXPECT_EQ(resolvePressurePreconditioner("ilut", 1000000), "ilut");
  EXPECT_NE(test::userErrorOf([] { makePressurePreconditioner("ilu0", 10); }).find("valid: auto, ilut, amg"),
            std::string::npos);
}
