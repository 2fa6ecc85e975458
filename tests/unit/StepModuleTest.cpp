// Step modules (sph/solver/StepModule.hpp): the table's order, "model only what a scene needs" (a module the
// scene does not need is not created), and one module run on a small cloud without a case directory.
#include "sph/solver/StepModule.hpp"

#include "../support/StaticRegistry.hpp"

#include <gtest/gtest.h>

#include <algorithm>

using namespace sph;

namespace {
std::vector<std::string> created(const IsphSettings<2>& s, bool walls) {
  StepScene<2> scene{s, walls, {}, "ilu0", false};
  scene.registry = &staticRegistry();
  std::vector<std::string> names;
  for (const auto& e : stepModules<2>())
    if (e.make(scene)) names.push_back(e.name);
  return names;
}
} // namespace

TEST(StepModule, TableIsInStepOrder) {
  std::vector<std::string> names;
  for (const auto& e : stepModules<2>()) names.push_back(e.name);
  const std::vector<std::string> expected{"midpoint", "neighbours", "freeSurface", "densityRelaxation", "surfaceCollision", "stencils", "positiveLaplacian",
                                          "spray", "shiftingGradient", "walls", "viscosity", "bodyForce", "projection", "shifting", "domain"};
  EXPECT_EQ(names, expected);
  ASSERT_EQ(stepModules<3>().size(), stepModules<2>().size());
}

TEST(StepModule, AScenePaysOnlyForWhatItNeeds) {
  IsphSettings<2> s;
  s.parameters.set("shifting.enabled", false); // inviscid, no body force, no walls, no shifting
  EXPECT_EQ(created(s, false), (std::vector<std::string>{"neighbours", "stencils", "projection", "domain"}));
  s.viscosity = 0.1;
  s.bodyForce = Vec<2>(0, -9.81);
  s.parameters.set("shifting.enabled", true);
  EXPECT_EQ(created(s, true), (std::vector<std::string>{"neighbours", "stencils", "shiftingGradient", "walls", "viscosity", "bodyForce",
                                                        "projection", "shifting", "domain"}));
  s.parameters.set("freeSurface.enabled", true); // a free surface adds its detection and the spray rows, nothing else
  EXPECT_EQ(created(s, true), (std::vector<std::string>{"neighbours", "freeSurface", "stencils", "spray", "shiftingGradient", "walls",
                                                        "viscosity", "bodyForce", "projection", "shifting", "domain"}));
  s.parameters.set("densityRelaxation", 0.05); // the stabilised projection adds its density measurement
  EXPECT_EQ(created(s, true), (std::vector<std::string>{"neighbours", "freeSurface", "densityRelaxation", "stencils", "spray",
                                                        "shiftingGradient", "walls", "viscosity", "bodyForce", "projection",
                                                        "shifting", "domain"}));
  s.parameters.set("positiveLaplacian.enabled", true); // the positive blend of the PPE Laplacian's rows
  EXPECT_EQ(created(s, true), (std::vector<std::string>{"neighbours", "freeSurface", "densityRelaxation", "stencils",
                                                        "positiveLaplacian", "spray", "shiftingGradient", "walls", "viscosity",
                                                        "bodyForce", "projection", "shifting", "domain"}));
  s.parameters.set("surfaceCollision.enabled", true); // collisions of the surface and spray particles
  EXPECT_EQ(created(s, true), (std::vector<std::string>{"neighbours", "freeSurface", "densityRelaxation", "surfaceCollision",
                                                        "stencils", "positiveLaplacian", "spray", "shiftingGradient", "walls",
                                                        "viscosity", "bodyForce", "projection", "shifting", "domain"}));
  s.parameters.set("surfaceCollision.enabled", false);
  s.ppeLaplacian = "EDGE_CUBIC"; // some rows beyond the neighbour list: nothing of NORMAL's to blend them with
  EXPECT_THROW(created(s, true), UserError);
}

TEST(StepModule, BodyForceAddsToThePredictedVelocityOfFluidRows) {
  IsphSettings<2> s;
  s.bodyForce = Vec<2>(1.0, -2.0);
  StepScene<2> scene{s, true, {}, "ilu0", false};
  std::unique_ptr<StepModule<2>> module;
  for (const auto& e : stepModules<2>())
    if (e.name == "bodyForce") module = e.make(scene);
  ASSERT_TRUE(module);
  ParticleCloud<2> cloud(3);
  cloud.vector("velocity").setConstant(0.5);
  SolverState<2> solver;
  solver.fluid = {1, 0, 1}; // particle 1 is a wall
  Boundaries<2> boundaries;
  StepInfo info;
  StepState<2> st{s, solver, boundaries, cloud, info};
  st.n = 3;
  st.dt = 0.25;
  module->run(st);
  ASSERT_TRUE(st.predicted.has_value());
  const auto& us = *st.predicted;
  EXPECT_EQ(us.row(0), Eigen::RowVector2d(0.75, 0.0));
  EXPECT_EQ(us.row(1), Eigen::RowVector2d(0.5, 0.5)); // walls: untouched
  EXPECT_EQ(us.row(2), Eigen::RowVector2d(0.75, 0.0));
  EXPECT_EQ(cloud.vector("velocity").row(0), Eigen::RowVector2d(0.5, 0.5)); // u itself is not changed
}

// timeScheme midpoint (MidpointConfiguration.cpp): the fluid, not the walls, moves (1 - theta) dt u^n before the
// operators are built, and the projection is told how far; the run's first step does not move and projects fully;
// theta = 1 is refused.
TEST(StepModule, MidpointMovesTheFluidToWhereItsVelocityBelongs) {
  IsphSettings<2> s;
  s.parameters.set("timeScheme", std::string("midpoint"));
  s.parameters.set("projectionTheta", 0.5);
  StepScene<2> scene{s, true, {}, "ilu0", false};
  std::unique_ptr<StepModule<2>> module;
  for (const auto& e : stepModules<2>())
    if (e.name == "midpoint") module = e.make(scene);
  ASSERT_TRUE(module);
  ParticleCloud<2> cloud(2);
  cloud.vector("velocity").setConstant(2.0);
  SolverState<2> solver;
  solver.fluid = {1, 0}; // particle 1 is a wall
  Boundaries<2> boundaries;
  StepInfo info;
  StepState<2> first{s, solver, boundaries, cloud, info};
  first.n = 2;
  first.dt = 0.1;
  module->run(first); // the run's first step
  EXPECT_TRUE(first.fullProjection);
  EXPECT_EQ(first.moved, 0.0);
  EXPECT_EQ(cloud.position.row(0), Eigen::RowVector2d(0, 0));
  StepState<2> later{s, solver, boundaries, cloud, info};
  later.n = 2;
  later.dt = 0.1;
  later.stepsBefore = 7;
  module->run(later);
  EXPECT_FALSE(later.fullProjection);
  EXPECT_EQ(later.moved, 0.5);
  EXPECT_NEAR(cloud.position(0, 0), 0.1, 1e-15); // (1 - 0.5) * 0.1 * 2
  EXPECT_EQ(cloud.position.row(1), Eigen::RowVector2d(0, 0)); // walls stay
  s.parameters.set("projectionTheta", 1.0);
  for (const auto& e : stepModules<2>())
    if (e.name == "midpoint") EXPECT_THROW(e.make(scene), UserError);
  s.parameters.set("timeScheme", std::string("euler"));
  for (const auto& e : stepModules<2>())
    if (e.name == "midpoint") EXPECT_EQ(e.make(scene), nullptr);
}

namespace {
// The domain module on a container circle of radius 1 about the origin (a wall particle at r = 1.05, boundary point
// (1, 0)) with wallClearance c (in dx = 0.1): fluid particles at the given positions and velocities.
struct CurvedWallScene {
  IsphSettings<2> s;
  ParticleCloud<2> cloud{3};
  SolverState<2> solver;
  Boundaries<2> boundaries;
  StepInfo info;
  CurvedWallScene(double clearance, Vec<2> x1, Vec<2> x2, Eigen::RowVector2d u1, Eigen::RowVector2d u2) {
    s.dx = 0.1;
    s.domain.lo = Vec<2>(-2, -2);
    s.domain.hi = Vec<2>(2, 2);
    s.parameters.set("wallClearance", clearance);
    cloud.setX(0, Vec<2>(1.05, 0.0));
    cloud.setX(1, x1);
    cloud.setX(2, x2);
    cloud.volume.setConstant(0.01);
    cloud.vector("boundaryPoint").row(0) = Eigen::RowVector2d(1.0, 0.0);
    auto& u = cloud.vector("velocity");
    u.row(1) = u1;
    u.row(2) = u2;
    solver.fluid = {0, 1, 1};
    solver.walls = {0};
  }
  void run() {
    StepScene<2> scene{s, true, {}, "ilu0", false};
    std::unique_ptr<StepModule<2>> module;
    for (const auto& e : stepModules<2>())
      if (e.name == "domain") module = e.make(scene);
    ASSERT_TRUE(module);
    StepState<2> st{s, solver, boundaries, cloud, info};
    st.n = 3;
    st.h = 0.12;
    st.neighbours = buildNeighbourList<2>(cloud, s.domain, {s.kernel, st.h, s.backend, &solver.fluid, 0});
    module->run(st);
  }
};
} // namespace

TEST(StepModule, DomainPutsAParticleBackThroughTheCurvedWallItCrossed) {
  // a fluid particle that has crossed to r = 1.02, moving outwards; a second fluid particle well inside
  CurvedWallScene w(0.0, Vec<2>(1.02, 0.01), Vec<2>(0.95, 0.0), {2.0, 0.5}, {1.0, 0.0});
  w.run();
  const auto& u = w.cloud.vector("velocity");
  EXPECT_EQ(w.info.wallReflections, 1);
  EXPECT_NEAR((w.cloud.x(1) - Vec<2>(0.98, 0.01)).norm(), 0, 1e-14); // reflected through the tangent x = 1
  EXPECT_NEAR(u(1, 0), 0.0, 1e-14);                                    // its normal velocity is the wall's (0)
  EXPECT_NEAR(u(1, 1), 0.5, 1e-14);                                    // the tangential one is kept
  EXPECT_EQ(w.cloud.x(2), Vec<2>(0.95, 0.0));                          // inside: untouched
}

// wallClearance 0.5 (dx = 0.1): a particle 0.03 from the wall (x = 0.97) is put back to 0.07 from it, through the
// plane 0.05 from the wall; one 0.06 from it is not touched. Box faces keep the same clearance.
TEST(StepModule, WallClearanceKeepsFluidHalfASpacingOffTheWall) {
  CurvedWallScene w(0.5, Vec<2>(0.97, 0.01), Vec<2>(0.94, 0.0), {2.0, 0.5}, {1.0, 0.0});
  w.run();
  EXPECT_EQ(w.info.wallReflections, 1);
  EXPECT_NEAR((w.cloud.x(1) - Vec<2>(0.93, 0.01)).norm(), 0, 1e-14);
  EXPECT_NEAR(w.cloud.vector("velocity")(1, 0), 0.0, 1e-14);
  EXPECT_EQ(w.cloud.x(2), Vec<2>(0.94, 0.0));
  CurvedWallScene box(0.5, Vec<2>(-1.98, 0.5), Vec<2>(0.0, 0.0), {-1.0, 0.0}, {0.0, 0.0}); // 0.02 from the face x = -2
  box.run();
  EXPECT_NEAR(box.cloud.x(1)[0], -1.92, 1e-14); // reflected through x = -1.95
  EXPECT_EQ(box.cloud.vector("velocity")(1, 0), 0.0);
}
