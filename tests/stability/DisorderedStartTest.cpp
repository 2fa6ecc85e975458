// Hard case 1: the Re 100 cavity (50 x 50, FULL_INVERSE2, shifting) started from fluid particles displaced at
// random by up to +-0.5 dx in each direction (geometry `disorder: {epsilon: 0.5}`, the largest the loader
// accepts: neighbours may start almost on top of each other), run to t = 2 L/U. It must stay bounded and finite
// (max speed below 1.5 U) and develop the same flow as the lattice start: kinetic energy at t = 2 within 2 % of
// the lattice run's (measured: ratio 0.9994, max speed 0.946 U vs 0.952 U).
#include "HardCaseRun.hpp"

using namespace sph::test;

namespace {

const CaseOverrides kToT2 = {{"system/controlDict.yaml", {{"endTime", "endTime: 2"}, {"writeInterval", "writeInterval: 2"}}}};

} // namespace

TEST(Stability, Re100CavityFromHalfSpacingDisorderStaysBoundedAndMatchesTheLatticeStart) {
  const HardCaseRun disordered = runHardCase("lidDrivenCavityRe100", "disorderedStart", kToT2, [](const fs::path& dir) {
    ASSERT_TRUE(replaceOnce(dir / "constant/geometry.yaml", "marker: fluid}", "marker: fluid, disorder: {epsilon: 0.5, seed: 1}}"));
  });
  expectBoundedAndFinite(disordered, 1.5); // U = 1 (the lid)
  const HardCaseRun lattice = runHardCase("lidDrivenCavityRe100", "latticeStart", kToT2);
  expectBoundedAndFinite(lattice, 1.5);
  ASSERT_FALSE(disordered.steps.empty());
  ASSERT_FALSE(lattice.steps.empty());
  const double ke = disordered.steps.back().kineticEnergy, keLattice = lattice.steps.back().kineticEnergy;
  std::cout << "disordered start: KE(t = 2) " << ke << ", lattice start " << keLattice << ", ratio " << ke / keLattice
            << "; max speed " << maxSpeedOf(disordered.steps) << " vs " << maxSpeedOf(lattice.steps) << "\n";
  EXPECT_NEAR(ke / keLattice, 1.0, 0.02);
}
