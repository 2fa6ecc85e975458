// Surface collisions (sph/solver/modules/SurfaceCollision.cpp, the MPS collision model of Lee et al. 2011): two
// spray particles 0.45 dx apart, alone in a periodic box without gravity, move ballistically. Closing at 2 U, with
// restitution 0 both stop, with restitution 1 they swap velocities; the momentum stays zero. A receding pair, a
// pair 0.55 dx apart (beyond the default distance 0.5 dx) and the same pair without the module keep their
// velocities (the negative controls). A scene without a free surface refuses the setting.
#include "sph/solver/IsphSolver.hpp"
#include "sph/solver/StepModule.hpp"

#include "../support/StaticRegistry.hpp"

#include <gtest/gtest.h>

using namespace sph;

namespace {
struct Pair {
  Vec<2> u0, u1;
  double distance;
};
// One step of two particles at gap (units of dx) with velocities +-speed along x.
Pair collide(double gap, double speed, bool enabled, double restitution = 0.0) {
  ParticleCloud<2> cloud(2);
  cloud.setX(0, Vec<2>(10.0, 10.0));
  cloud.setX(1, Vec<2>(10.0 + gap, 10.0));
  cloud.volume.setOnes();
  auto& u = cloud.vector("velocity");
  u.setZero();
  u(0, 0) = speed;
  u(1, 0) = -speed;
  IsphSettings<2> s;
  s.domain.lo = Vec<2>::Zero();
  s.domain.hi = Vec<2>::Constant(20.0);
  s.domain.periodic = {true, true};
  s.dtFixed = 0.01;
  s.parameters.set("shifting.enabled", false);
  s.parameters.set("freeSurface.enabled", true);
  s.parameters.set("surfaceCollision.enabled", enabled);
  s.parameters.set("surfaceCollision.restitution", restitution);
  IsphSolver<2> solver(staticRegistry(), s, cloud, Boundaries<2>::allFluid(cloud.size()));
  solver.step();
  const auto& v = cloud.vector("velocity");
  return {v.row(0).transpose(), v.row(1).transpose(), (cloud.x(1) - cloud.x(0)).norm()};
}
} // namespace

TEST(SurfaceCollision, AnApproachingSprayPairStopsOrBouncesAndKeepsItsMomentum) {
  const Pair still = collide(0.45, 1.0, true);
  EXPECT_NEAR(still.u0.norm(), 0.0, 1e-12);
  EXPECT_NEAR(still.u1.norm(), 0.0, 1e-12);
  EXPECT_NEAR(still.distance, 0.45, 1e-12);
  const Pair bounce = collide(0.45, 1.0, true, 1.0);
  EXPECT_NEAR(bounce.u0.x(), -1.0, 1e-12);
  EXPECT_NEAR(bounce.u1.x(), 1.0, 1e-12);
  EXPECT_NEAR((bounce.u0 + bounce.u1).norm(), 0.0, 1e-12);
  EXPECT_NEAR(bounce.distance, 0.45 + 2 * 0.01, 1e-12);
}

TEST(SurfaceCollision, RecedingDistantAndUnmodelledPairsKeepTheirVelocities) {
  const Pair receding = collide(0.45, -1.0, true);
  EXPECT_NEAR(receding.u0.x(), -1.0, 1e-12);
  EXPECT_NEAR(receding.u1.x(), 1.0, 1e-12);
  const Pair distant = collide(0.55, 1.0, true);
  EXPECT_NEAR(distant.u0.x(), 1.0, 1e-12);
  EXPECT_NEAR(distant.distance, 0.55 - 2 * 0.01, 1e-12);
  const Pair off = collide(0.45, 1.0, false); // without the module the pair closes in
  EXPECT_NEAR(off.u0.x(), 1.0, 1e-12);
  EXPECT_NEAR(off.distance, 0.45 - 2 * 0.01, 1e-12);
}

TEST(SurfaceCollision, ASceneWithoutAFreeSurfaceRefusesIt) {
  IsphSettings<2> s;
  s.parameters.set("surfaceCollision.enabled", true);
  StepScene<2> scene{s, false, {}, "ilu0", false};
  scene.registry = &staticRegistry();
  bool refused = false;
  for (const auto& e : stepModules<2>())
    if (e.name == "surfaceCollision") {
      try {
        e.make(scene);
      } catch (const UserError& err) {
        refused = std::string(err.what()).find("no free surface") != std::string::npos;
      }
    }
  EXPECT_TRUE(refused);
}
