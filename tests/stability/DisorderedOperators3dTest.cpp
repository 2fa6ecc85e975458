// Hard case 6: 3D operators on strongly disordered clouds. The accuracy study (sph::runStudy, as sphVerify
// --dim 3) on phi = sin(pi x) sin(pi y) sin(pi z) over [0, 2]^3, 24^3 particles (dx = 1/12), each displaced at
// random by up to +-0.4 dx and +-0.5 dx per direction (two seeds each), truncated support at the cloud's edge.
// For FULL_INVERSE2, FULL_INVERSE2_ROBUST (Laplacian, exact value scale 3 pi^2 = 29.6) and FULL_INVERSE2_HESSIAN
// (second derivatives, scale pi^2 = 9.87): every error finite (no NaN anywhere in the cloud), errors within the
// bounds below (about twice the largest measured: worst component RMS 0.247 interior, 0.764 over all particles,
// see docs/results/stability.md), and the ill-conditioned rows counted: FULL_INVERSE2 flags more rows on the
// disordered clouds than on the lattice (measured 10 459-12 335 of 13 824, lattice 3 176), the robust model none.
#include "sph/verify/AccuracyStudy.hpp"

#include "../support/StaticRegistry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using namespace sph;

namespace {

constexpr Index kN = 24;
// Bounds on the RMS error, interior (farther than three support radii from the edge) and over all particles.
constexpr double kInteriorRmsBound = 0.5, kAllRmsBound = 1.5;

StudyResult study(const std::string& model, double eps, std::uint64_t seed) {
  StudyCase c;
  c.dim = 3;
  c.n = kN;
  c.eps = eps;
  c.seed = seed;
  return runStudy(staticRegistry(), staticRegistry().find(model), c);
}

} // namespace

TEST(Stability, ThreeDimensionalOperatorsOnHalfSpacingDisorderStayFiniteAndBounded) {
  for (const std::string model : {"FULL_INVERSE2", "FULL_INVERSE2_ROBUST", "FULL_INVERSE2_HESSIAN"}) {
    const Index latticeFlagged = study(model, 0.0, 1).illConditioned;
    for (const double eps : {0.4, 0.5})
      for (const std::uint64_t seed : {1u, 2u}) {
        SCOPED_TRACE(model + " eps " + std::to_string(eps) + " seed " + std::to_string(seed));
        const StudyResult r = study(model, eps, seed);
        EXPECT_EQ(r.particles, kN * kN * kN);
        EXPECT_GT(r.interior, 0);
        double worstInterior = 0, worstAll = 0;
        for (const auto& q : r.errors) {
          EXPECT_TRUE(std::isfinite(q.rmseAll) && std::isfinite(q.maxAll)) << q.quantity;
          EXPECT_TRUE(std::isfinite(q.rmseInterior) && std::isfinite(q.maxInterior)) << q.quantity;
          worstInterior = std::max(worstInterior, q.rmseInterior);
          worstAll = std::max(worstAll, q.rmseAll);
        }
        std::cout << model << " eps " << eps << " seed " << seed << ": worst RMS interior " << worstInterior << ", all "
                  << worstAll << ", ill-conditioned rows " << r.illConditioned << " (lattice " << latticeFlagged
                  << "), fallback rows " << r.fallbackRows << " of " << r.particles << "\n";
        EXPECT_LT(worstInterior, kInteriorRmsBound);
        EXPECT_LT(worstAll, kAllRmsBound);
        EXPECT_LE(r.illConditioned, r.particles);
        if (model == "FULL_INVERSE2_ROBUST") EXPECT_EQ(r.illConditioned, 0);
        else EXPECT_GT(r.illConditioned, latticeFlagged);
      }
  }
}
