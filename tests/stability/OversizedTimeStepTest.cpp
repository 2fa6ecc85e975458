// Hard case 5: the Re 100 cavity with a fixed time step 50 times its CFL limit (deltaT = 0.26; the adaptive
// step is cfl h / U = 0.2 x 0.026 / 1 = 0.0052). The health guard must stop it within a few steps with one line
// naming the step, the field and a particle, exit 1, and write VTK/crash.vtp with the offending particles marked.
#include "HardCaseRun.hpp"

using namespace sph::test;

TEST(Stability, TimeStepFiftyTimesTheCflLimitIsStoppedByTheHealthGuard) {
  const HardCaseRun r = runHardCase("lidDrivenCavityRe100", "oversizedTimeStep",
                                    {{"system/controlDict.yaml", {{"endTime", "endTime: 5"}, {"cfl", "deltaT: 0.26"}}}});
  const long step = expectGuardStop(r, "velocity");
  EXPECT_GE(step, 1);
  EXPECT_LE(step, 5);
  EXPECT_TRUE(contains(r.result.err, "no checkpoint was written yet; try a smaller cfl or deltaT")) << r.result.err;
  ASSERT_FALSE(r.steps.empty());
  EXPECT_EQ(r.steps.back().step, step); // the failed step is the last one logged
  EXPECT_FALSE(r.steps.back().finite() && r.steps.back().maxSpeed < 100); // it blew up or broke the speed bound
}
