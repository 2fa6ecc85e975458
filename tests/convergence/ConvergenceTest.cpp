// Convergence claims of every registered gradient, Laplacian and Hessian model, and the seed's qualitative findings.
//
// Study: sph::runStudy (AccuracyStudy.hpp), 2D, phi = sin(pi x) sin(pi y) on [0,2]^2, Wendland C2, h = 1.3 dx,
// truncated cloud, region "interior" (farther than three support radii from the edge), n = 40, 80, 160.
// Observed order = log(e(80) / e(160)) / log 2 (the two finest levels).
//
// Claims (ModelInfo::regime / order) are checked per model, picked up from the registry with no edit here:
//   Regular    -> eps = 0 must reach the claimed order;
//   Disordered -> eps = 0 and eps = 0.2 (seeds 1, 2, 3) must reach it;
//   None       -> no claim (skipped).
// Every Hessian component must reach the claim. The claim itself is the threshold (no tolerance).
//
// Measured (interior RMSE at n = 40 / 80 / 160, rate 80->160; eps = 0 is seed independent):
//   eps = 0: every corrected model (all (2*) and (2) forms, FULL_INVERSE2 and its Hessian) gives the same
//            lattice stencil: 6.62e-2 / 1.71e-2 / 3.96e-3, rate 2.11 (40->80: 1.96);
//            FULL_INVERSE2_ROBUST 9.04e-2 / 2.33e-2 / 5.42e-3, rate 2.11; Hessian dxy 3.84e-2 / 9.26e-3 /
//            2.56e-3, rate 1.85; NORMAL 0.362 / 0.323 / 0.288, rate 0.16.
//   eps = 0.2, seed 1 (seeds 2, 3 within a few per cent):
//            FULL_INVERSE2           0.111 / 4.55e-2 / 2.18e-2  rate 1.06 (seeds 2, 3: 1.08, 1.11)
//            FULL_INVERSE2_ROBUST    0.106 / 3.81e-2 / 1.60e-2  rate 1.25
//            FULL_INVERSE2_HESSIAN   rates dxx 1.02, dyy 1.02, dxy 0.99 (lowest over seeds: 0.992)
//            FULL_INVERSE2_ROBUST_HESSIAN rates 1.10, 1.13, 1.01 (lowest over seeds: 1.007)
//            PART_INVERSE2           0.129 / 7.58e-2 / 6.78e-2  rate 0.16
//            NAIVE2                  0.186 / 0.134 / 0.120      rate 0.16
//            SUM2                    0.282 / 0.286 / 0.304      rate -0.09
//            NAIVE2STAR              0.308 / 0.303 / 0.316      rate -0.06
//            SUM2STAR                0.280 / 0.284 / 0.301      rate -0.09
//            INVERSE2STAR            0.284 / 0.288 / 0.306      rate -0.09
//            NORMAL                  8.24 / 16.3 / 33.0         rate -1.01 (diverges ~ O(h^-1))
//   So at eps = 0.2, n = 160: FULL_INVERSE2 (2.2e-2) < PART_INVERSE2 (6.8e-2) < NAIVE2 (0.12) < SUM2 (0.30),
//   the same ordering for seeds 1, 2, 3; SUM2 falls with the (2*) models.
//   3D FULL_INVERSE2, eps = 0: the interior region is empty at n = 10 and holds only ~4^3 particles near the
//   centre at n = 20 (interior RMSE 3.75e-2 at n = 20 but 0.107 at n = 40: too few points to measure a rate),
//   so the 3D smoke test uses the padded cloud (full supports everywhere) and region "all":
//   n = 10 / 20 / 40: 1.28 / 0.339 / 8.60e-2, rates 1.92 and 1.98.
#include "sph/verify/AccuracyStudy.hpp"

#include "../support/StaticRegistry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>


using namespace sph;

namespace {

const Registry& registry() { return staticRegistry(); }

const std::vector<Index> kLevels{40, 80, 160};
constexpr double kDisorder = 0.2;

// Interior (or all-particle) RMSE per quantity and level.
struct Series {
  std::vector<Index> n;
  std::map<std::string, std::vector<double>> rmse; // quantity -> one value per level
};

Series study(const std::string& model, double eps, std::uint64_t seed = 1, int dim = 2,
             const std::vector<Index>& levels = kLevels, bool padded = false, bool interior = true) {
  const auto& e = registry().find(model);
  Series s;
  s.n = levels;
  for (Index n : levels) {
    StudyCase c;
    c.dim = dim;
    c.n = n;
    c.eps = eps;
    c.seed = seed;
    c.padded = padded;
    const StudyResult r = runStudy(registry(), e, c);
    for (const auto& q : r.errors) s.rmse[q.quantity].push_back(interior ? q.rmseInterior : q.rmseAll);
  }
  return s;
}

// Observed order between the two finest levels (levels double).
double finestRate(const std::vector<double>& e) {
  const size_t k = e.size();
  return std::log(e[k - 2] / e[k - 1]) / std::log(2.0);
}

std::string describe(const Series& s) {
  std::ostringstream o;
  for (const auto& [q, e] : s.rmse) {
    o << "  " << q << ":";
    for (size_t k = 0; k < e.size(); ++k) o << " n=" << s.n[k] << " " << e[k];
    o << "  rate " << finestRate(e) << "\n";
  }
  return o.str();
}

// The rate check: every quantity has finite errors at every level and an observed order >= claimed.
::testing::AssertionResult reachesOrder(const Series& s, double claimed) {
  for (const auto& [q, e] : s.rmse) {
    for (double v : e)
      if (!std::isfinite(v)) return ::testing::AssertionFailure() << q << ": non-finite RMSE\n" << describe(s);
    if (!(finestRate(e) >= claimed))
      return ::testing::AssertionFailure() << q << ": observed order " << finestRate(e) << " < claimed " << claimed
                                           << "\n" << describe(s);
  }
  return ::testing::AssertionSuccess() << "every quantity reaches order " << claimed << "\n" << describe(s);
}

std::vector<std::string> claimedModels() {
  std::vector<std::string> v;
  for (auto k : {OperatorKind::Gradient, OperatorKind::Laplacian, OperatorKind::Hessian})
    for (const auto* e : registry().list(k)) v.push_back(e->info.name);
  return v;
}

std::vector<std::string> modelsWithRegime(Regime r) {
  std::vector<std::string> v;
  for (const auto& m : claimedModels())
    if (registry().find(m).info.regime == r) v.push_back(m);
  return v;
}

std::string paramName(const ::testing::TestParamInfo<std::string>& i) { return i.param; }

} // namespace

// --- the claim of every model ------------------------------------------------------------------------------

class ConvergenceClaim : public ::testing::TestWithParam<std::string> {};

TEST_P(ConvergenceClaim, InteriorRateReachesClaimedOrder) {
  const ModelInfo& info = registry().find(GetParam()).info;
  if (info.regime == Regime::None) GTEST_SKIP() << info.name << " declares no convergence regime";
  ASSERT_GT(info.order, 0.0) << info.name << " declares a regime but no order";
  EXPECT_TRUE(reachesOrder(study(info.name, 0.0), info.order)) << info.name << ", eps = 0";
  if (info.regime == Regime::Disordered)
    for (std::uint64_t seed : {1, 2, 3})
      EXPECT_TRUE(reachesOrder(study(info.name, kDisorder, seed), info.order))
          << info.name << ", eps = " << kDisorder << ", seed " << seed;
}
INSTANTIATE_TEST_SUITE_P(AllModels, ConvergenceClaim, ::testing::ValuesIn(claimedModels()), paramName);

// --- negative controls: the rate check can fail ------------------------------------------------------------

TEST(ConvergenceNegativeControl, NormalFailsAFirstOrderClaim) {
  ASSERT_EQ(registry().find("NORMAL").info.regime, Regime::None);
  for (double eps : {0.0, kDisorder}) {
    const Series s = study("NORMAL", eps);
    EXPECT_FALSE(reachesOrder(s, 1.0)) << "NORMAL, eps = " << eps << "\n" << describe(s);
    EXPECT_LT(finestRate(s.rmse.at("laplacian")), 1.0);
  }
}

// The linear-exact corrected gradient is first order under disorder, so it must fail the quadratic-exact
// gradient's claim there: the gradient rate check can fail too.
TEST(ConvergenceNegativeControl, CorrectedGradientFailsTheQuadraticClaimUnderDisorder) {
  const double claimed = registry().find("QUADRATIC_GRADIENT").info.order;
  const Series s = study("CORRECTED_GRADIENT", kDisorder);
  EXPECT_FALSE(reachesOrder(s, claimed)) << describe(s);
  for (const auto& [q, e] : s.rmse) EXPECT_LT(finestRate(e), 1.5) << q << "\n" << describe(s);
}

// A model that claims convergence on regular lattices only must not meet it under disorder (else it should
// declare Disordered): the seed's "(2*) models plateau under disorder", also true of the (2) lumpings.
class RegularOnlyUnderDisorder : public ::testing::TestWithParam<std::string> {};

TEST_P(RegularOnlyUnderDisorder, InteriorRatePlateaus) {
  const ModelInfo& info = registry().find(GetParam()).info;
  const Series s = study(info.name, kDisorder);
  EXPECT_FALSE(reachesOrder(s, info.order)) << info.name;
  for (const auto& [q, e] : s.rmse) EXPECT_LT(finestRate(e), 0.9) << info.name << " " << q << "\n" << describe(s);
}
INSTANTIATE_TEST_SUITE_P(RegularModels, RegularOnlyUnderDisorder, ::testing::ValuesIn(modelsWithRegime(Regime::Regular)),
                         paramName);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(RegularOnlyUnderDisorder);

// --- the seed's qualitative findings (Fig. 1) --------------------------------------------------------------

TEST(SeedFindings, NormalDoesNotConverge) {
  for (double eps : {0.0, kDisorder}) {
    const Series s = study("NORMAL", eps);
    const auto& e = s.rmse.at("laplacian");
    EXPECT_GE(e.back(), 0.5 * e.front()) << "eps = " << eps << "\n" << describe(s);
  }
}

TEST(SeedFindings, OnlyFullInverseConvergesOnDisorderedClouds) {
  for (std::uint64_t seed : {1, 2, 3}) {
    const Series full = study("FULL_INVERSE2", kDisorder, seed);
    EXPECT_GE(finestRate(full.rmse.at("laplacian")), 0.9) << "seed " << seed << "\n" << describe(full);
    for (const char* m : {"NAIVE2STAR", "SUM2STAR", "INVERSE2STAR"}) {
      const Series s = study(m, kDisorder, seed);
      EXPECT_LT(finestRate(s.rmse.at("laplacian")), 0.5) << m << ", seed " << seed << "\n" << describe(s);
    }
  }
}

TEST(SeedFindings, OrderingOfTheMixedTermModelsUnderDisorder) {
  const std::vector<Index> finest{160};
  for (std::uint64_t seed : {1, 2, 3}) {
    auto e = [&](const char* m) { return study(m, kDisorder, seed, 2, finest).rmse.at("laplacian").at(0); };
    const double full = e("FULL_INVERSE2"), part = e("PART_INVERSE2"), naive = e("NAIVE2"), sum = e("SUM2");
    EXPECT_LT(full, part) << "seed " << seed;
    EXPECT_LT(part, naive) << "seed " << seed;
    EXPECT_LT(naive, sum) << "seed " << seed; // SUM2 plateaus with the (2*) lumpings (~0.30)
  }
}

// --- 3D smoke test -----------------------------------------------------------------------------------------

TEST(Convergence3D, FullInverseSecondOrderOnPaddedLattice) {
  const Series s = study("FULL_INVERSE2", 0.0, 1, 3, {10, 20}, /*padded=*/true, /*interior=*/false);
  EXPECT_TRUE(reachesOrder(s, 1.5)); // measured 1.92
}

// --- the edge of a cloud: every particle of the truncated cloud ----------------------------------------------
//
// All-particle RMSE of the Laplacian at n = 40 / 80 / 160 / 320 (scripts/edge_accuracy_study.sh,
// docs/results/edgeAccuracy.md):
//   eps = 0:   FULL_INVERSE2  0.359 / 0.128 / 0.0455 / 0.0161    rate 1.50 (edge rows one-sided: O(h) there)
//              EDGE_CUBIC     0.0582 / 0.0144 / 0.00359 / 0.000898  rate 2.00
//   eps = 0.2: FULL_INVERSE2  0.394 / 0.145 / 0.0515 / 0.0247    rate 1.49, 1.06
//              EDGE_CUBIC     0.0776 / 0.0187 / 0.00473 / 0.00135  rate 1.98, 1.81
// GMLS of order 3 (Compadre, the same lattice clouds, figures of the issue "As accurate at the edge as inside"):
//   eps = 0: 0.0882 / 0.0221 / 0.00552, eps = 0.2: 0.0742 / 0.0186 / 0.00463 at n = 80 / 160 / 320.

TEST(EdgeConvergence, EdgeCubicIsSecondOrderOverAllParticlesAndFullInverseIsNot) {
  for (double eps : {0.0, kDisorder}) {
    const Series edge = study("EDGE_CUBIC", eps, 1, 2, kLevels, false, /*interior=*/false);
    EXPECT_TRUE(reachesOrder(edge, 1.8)) << "eps = " << eps;
    const Series seed = study("FULL_INVERSE2", eps, 1, 2, kLevels, false, /*interior=*/false);
    EXPECT_LT(finestRate(seed.rmse.at("laplacian")), 1.6) << "eps = " << eps << "\n" << describe(seed); // negative control
  }
}

TEST(EdgeConvergence, EdgeCubicBeatsCubicGmlsOverAllParticles) {
  const std::vector<Index> levels{80, 160, 320};
  const std::map<double, std::vector<double>> gmls{{0.0, {0.0882, 0.0221, 0.00552}}, {kDisorder, {0.0742, 0.0186, 0.00463}}};
  for (const auto& [eps, reference] : gmls) {
    const Series s = study("EDGE_CUBIC", eps, 1, 2, levels, false, /*interior=*/false);
    for (size_t k = 0; k < levels.size(); ++k)
      EXPECT_LE(s.rmse.at("laplacian")[k], reference[k]) << "eps = " << eps << ", n = " << levels[k] << "\n" << describe(s);
  }
}
