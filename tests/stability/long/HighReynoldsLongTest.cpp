// Hard case 2 (label stability-long): the Re = 10 000 cavity at 100 x 100 (HighReynoldsCase.hpp) to t = 100 L/U
// with shifting, ~38 500 steps if it stays stable (hours on one core). It must either stay bounded and finite
// throughout (max speed below 2 U) or be stopped cleanly by the health guard; the test prints which. Measured
// when written: stopped at step 170 (t = 0.384), see HighReynoldsTest and docs/results/stability.md.
#include "../HardCaseRun.hpp"
#include "../HighReynoldsCase.hpp"

using namespace sph::test;

TEST(StabilityLong, Re10000Cavity100x100ToT100IsBoundedOrStoppedCleanly) {
  const HardCaseRun r = runHardCase("lidDrivenCavityRe1000", "re10000ToT100", re10000Overrides(100), dropSampleLines);
  expectBoundedOrGuardStop(r, 2 * kRe10000LidSpeed);
}
