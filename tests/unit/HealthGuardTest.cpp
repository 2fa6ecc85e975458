// HealthGuard: each check fires on its own fault with a one-line message naming the step, the field and the
// first offending particle, lists every offender, ignores wall particles, and passes a healthy state.
#include "sph/solver/HealthGuard.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace sph;

namespace {

struct Fixture {
  ParticleCloud<2> cloud{4};
  std::vector<char> fluid{1, 1, 1, 0};
  Box<2> domain;
  StepInfo info;
  HealthLimits limits;
  Fixture() {
    for (Index i = 0; i < 4; ++i) {
      cloud.setX(i, Vec<2>(0.2 * double(i + 1), 0.5));
      cloud.volume[i] = 0.01;
    }
    cloud.vector("velocity").setConstant(0.1);
    cloud.scalar("pressure").setZero();
    info.step = 12;
    info.time = 0.25;
    info.neighbourCount = {20, 20, 20, 20};
    limits.maxSpeed = 10;
    limits.minNeighbours = 6;
    limits.maxNeighbours = 64;
    limits.spacing = 0.02;
  }
  HealthVerdict check() const { return checkHealth<2>(cloud, fluid, domain, info, limits); }
};

} // namespace

TEST(HealthGuard, HealthyStatePasses) {
  Fixture f;
  EXPECT_TRUE(f.check().healthy()) << f.check().message;
}

TEST(HealthGuard, NonFiniteVelocityNamesStepFieldAndParticle) {
  Fixture f;
  f.cloud.vector("velocity")(1, 0) = std::numeric_limits<double>::quiet_NaN();
  f.cloud.vector("velocity")(2, 1) = std::numeric_limits<double>::infinity();
  f.cloud.vector("velocity")(3, 1) = std::numeric_limits<double>::infinity(); // a wall: not checked
  const auto v = f.check();
  EXPECT_EQ(v.field, "velocity");
  EXPECT_EQ(v.offenders, (std::vector<Index>{1, 2}));
  EXPECT_EQ(v.message.rfind("step 12 (t = 0.25): velocity is not healthy at particle 1 (x = 0.4 0.5, |u| = nan) and 1 more", 0), 0u)
      << v.message;
}

TEST(HealthGuard, SpeedBound) {
  Fixture f;
  f.cloud.vector("velocity").row(2) << 30, 40;
  const auto v = f.check();
  EXPECT_EQ(v.field, "velocity");
  EXPECT_NE(v.message.find("particle 2 (x = 0.6 0.5, |u| = 50, bound = 10)"), std::string::npos) << v.message;
}

TEST(HealthGuard, ParticleOutsideTheDomain) {
  Fixture f;
  f.cloud.setX(0, Vec<2>(1.5, 0.5));
  const auto v = f.check();
  EXPECT_EQ(v.field, "position (outside the domain)");
  EXPECT_NE(v.message.find("at particle 0 (x = 1.5 0.5"), std::string::npos) << v.message;
  f.cloud.setX(0, Vec<2>(1.01, 0.5)); // within one spacing of a wall face: tolerated
  EXPECT_TRUE(f.check().healthy());
}

TEST(HealthGuard, NeighbourCountsOutOfBounds) {
  Fixture f;
  f.info.neighbourCount = {20, 2, 99, 0}; // particle 3 is a wall
  const auto v = f.check();
  EXPECT_EQ(v.field, "neighbour count");
  EXPECT_EQ(v.offenders, (std::vector<Index>{1, 2}));
  EXPECT_NE(v.message.find("neighbour count is not healthy at particle 1 (x = 0.4 0.5, 2 neighbours, bounds [6, 64]) and 1 more"),
            std::string::npos) << v.message;
}

TEST(HealthGuard, SumsAndPpe) {
  Fixture f;
  f.info.kineticEnergy = std::numeric_limits<double>::infinity();
  EXPECT_EQ(f.check().message, "step 12 (t = 0.25): kinetic energy is not healthy (sum = inf)");
  f.info.kineticEnergy = 1;
  f.cloud.volume[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(f.check().field, "volume");
  f.cloud.volume[0] = 0.01;
  f.info.ppeConverged = false;
  f.info.ppeResidual = 0.5;
  f.info.ppeIterations = 2000;
  EXPECT_EQ(f.check().message, "step 12 (t = 0.25): pressure (PPE did not converge) is not healthy (PPE residual 0.5 after 2000 iterations)");
  f.info.ppeResidual = 1e-4; // not converged to the tolerance, but within maxPpeResidual
  EXPECT_TRUE(f.check().healthy());
}

TEST(HealthGuard, DefaultNeighbourBounds) {
  const auto [lo2, hi2] = defaultNeighbourBounds<2>(2.6, 1.0); // pi 2.6^2 = 21.2 lattice points
  EXPECT_EQ(lo2, 6);
  EXPECT_EQ(hi2, 64);
  EXPECT_EQ(defaultNeighbourBounds<3>(2.6, 1.0).first, 10);
}
