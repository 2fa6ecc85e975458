// Hard case 7 (label stability-long): the Re 100 cavity (50 x 50) run to t = 200 L/U, ten times past the steady
// state the regression stops at (steady-state stop off, ~38 500 steps). It must stay bounded and finite (max
// speed below 1.5 U at every step), stay steady (kinetic energy at t = 200 within 1 % of that at t = 100), and
// still match Ghia et al. (1982) within the Re 100 regression tolerance: RMS < SPH_RE100_RMS (0.01 U) and
// max < SPH_RE100_MAX (0.02 U) on both centrelines.
#include "../HardCaseRun.hpp"

#include "../../support/CentrelineDeviation.hpp"

using namespace sph::test;

TEST(StabilityLong, Re100CavityToT200StaysBoundedSteadyAndMatchesGhia) {
  const HardCaseRun r = runHardCase("lidDrivenCavityRe100", "re100ToT200",
                                    {{"system/controlDict.yaml",
                                      {{"endTime", "endTime: 200"}, {"writeInterval", "writeInterval: 10\ncheckpoint: {interval: 10, keep: 2}"}}},
                                     {"system/solver.yaml", {{"steadyStateTolerance", "steadyStateTolerance: 0"}}}});
  expectBoundedAndFinite(r, 1.5);
  ASSERT_FALSE(r.steps.empty());
  EXPECT_NEAR(r.steps.back().time, 200, 0.01);
  double keAt100 = 0;
  for (const auto& s : r.steps)
    if (s.time <= 100) keAt100 = s.kineticEnergy;
  const double ke = r.steps.back().kineticEnergy;
  const auto u = readDeviation(r.dir / "postProcessing/u_vertical_centreline_vs_reference.csv");
  const auto v = readDeviation(r.dir / "postProcessing/v_horizontal_centreline_vs_reference.csv");
  std::cout << "Re 100 to t = 200: KE(100) " << keAt100 << ", KE(200) " << ke << "; u RMS " << u.rms << " max " << u.max
            << "; v RMS " << v.rms << " max " << v.max << "\n";
  EXPECT_NEAR(ke / keAt100, 1.0, 0.01);
  EXPECT_LT(u.rms, SPH_RE100_RMS);
  EXPECT_LT(v.rms, SPH_RE100_RMS);
  EXPECT_LT(u.max, SPH_RE100_MAX);
  EXPECT_LT(v.max, SPH_RE100_MAX);
}
