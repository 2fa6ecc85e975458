// Hard case (label stability-long): Martin & Moyce's dam break as shipped (cases/damBreak2D, a / dx = 50) to
// T = t sqrt(2 g / a) = 20, through the impact on the far wall, the run-up, the overturning wave's plunge and the
// splashes: it must finish (exit 0, no guard stop) with every step finite, every speed below 10 sqrt(2 g 2a)
// = 15 m/s (measured on 2 threads: 5.4 m/s, in the splash of the impact) and the fluid volume within 0.5 % of its
// start at every step (measured 0.46 % on 2 threads). The negative control: without surfaceCollision two surface
// particles of a thin sheet meet and the health guard stops the run (measured on 2 threads: T = 16.25, 162 m/s).
// About 8 minutes on one core for both.
#include "../HardCaseRun.hpp"

using namespace sph::test;

namespace {
constexpr double kT = 18.5286; // T = t sqrt(2 g / a), a = 57.15 mm
constexpr double kFreeFallSpeed = 1.4977; // sqrt(2 g 2a)

void removeLine(const fs::path& file, const std::string& startingWith) {
  std::stringstream text;
  text << std::ifstream(file).rdbuf();
  std::string s = text.str();
  const auto at = s.find("\n" + startingWith);
  ASSERT_NE(at, std::string::npos) << startingWith << " in " << file;
  s.erase(at, s.find('\n', at + 1) - at);
  std::ofstream(file) << s;
}
} // namespace

TEST(StabilityLong, DamBreakToT20FinishesWithBoundedSpeeds) {
  const HardCaseRun r = runHardCase("damBreak2D", "damBreakToT20", {});
  expectBoundedAndFinite(r, 10 * kFreeFallSpeed);
  ASSERT_FALSE(r.steps.empty());
  EXPECT_GT(r.steps.back().time * kT, 19.99);
  const double drift = volumeDrift(r.dir);
  std::cout << "dam break to T = 20: largest volume drift " << drift << "\n";
  EXPECT_LT(drift, 0.005);
}

TEST(StabilityLong, DamBreakWithoutCollisionsIsStoppedByTheGuard) {
  const HardCaseRun r = runHardCase("damBreak2D", "damBreakToT20NoCollisions", {},
                                    [](const fs::path& dir) { removeLine(dir / "system/solver.yaml", "surfaceCollision:"); });
  expectGuardStop(r, "velocity");
  ASSERT_FALSE(r.steps.empty());
  EXPECT_LT(r.steps.back().time * kT, 20.0);
}
