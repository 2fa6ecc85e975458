// Boundary-condition models (sph/boundary): wall velocity and acceleration at the boundary points, the velocity
// extension, and the table the case files select from.
#include "sph/boundary/BoundaryConditionTable.hpp"
#include "sph/core/Error.hpp"

#include <gtest/gtest.h>

#include <algorithm>

using namespace sph;

namespace {

template <int D> WallPoints<D> points(std::vector<Vec<D>> x, std::vector<Vec<D>> b) {
  WallPoints<D> w;
  for (size_t k = 0; k < x.size(); ++k) w.particle.push_back(Index(k));
  w.position = std::move(x);
  w.boundaryPoint = std::move(b);
  return w;
}

} // namespace

TEST(BoundaryCondition, TableNamesEveryMarkerTypeAndNoOther) {
  const auto names = markerTypeNames();
  for (const char* n : {"fluid", "wall", "lid", "slipWall"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  for (const char* n : {"inlet", "outlet", "probe"}) // no model provides them: refused by the case loader
    EXPECT_EQ(std::find(names.begin(), names.end(), n), names.end()) << n;
  EXPECT_EQ(findBoundaryCondition("inlet"), nullptr);
  ASSERT_NE(findBoundaryCondition("wall"), nullptr);
  EXPECT_FALSE(findBoundaryCondition("wall")->info.description.empty());
}

TEST(BoundaryCondition, FixedNoSlipWallMirrorsTheVelocity) {
  auto bc = makeBoundaryCondition<2>("wall", {});
  auto w = points<2>({Vec<2>(-0.5, 0.3)}, {Vec<2>(0.0, 0.3)});
  bc->setUp(w);
  EXPECT_EQ(w.velocity[0], Vec<2>::Zero());
  EXPECT_EQ(w.acceleration[0], Vec<2>::Zero());
  std::vector<Vec<2>> out(1);
  bc->extendVelocity(w, {Vec<2>(0.25, -2.0)}, out);
  EXPECT_EQ(out[0], Vec<2>(-0.25, 2.0)); // the mean of wall and mirror values is the wall's velocity, 0
}

TEST(BoundaryCondition, MovingWallTakesItsVelocityAtTheSurface) {
  auto bc = makeBoundaryCondition<2>("lid", {{"value", {100, 0}}});
  auto w = points<2>({Vec<2>(3, 100.5)}, {Vec<2>(3, 100)});
  bc->setUp(w);
  std::vector<Vec<2>> out(1);
  bc->extendVelocity(w, {Vec<2>(90, 1)}, out);
  EXPECT_EQ(out[0], Vec<2>(110, -1));
}

TEST(BoundaryCondition, RotatingWallMovesTangentiallyWithCentripetalAcceleration) {
  // omega = 2 about (1, 1): U(b) = omega (-(b_y - 1), b_x - 1), a(b) = -omega^2 (b - c)
  auto bc = makeBoundaryCondition<2>("wall", {{"angularVelocity", {2.0}}, {"centre", {1.0, 1.0}}});
  auto w = points<2>({Vec<2>(1.0, 0.4), Vec<2>(1.6, 1.0)}, {Vec<2>(1.0, 0.5), Vec<2>(1.5, 1.0)});
  bc->setUp(w);
  EXPECT_NEAR((w.velocity[0] - Vec<2>(1.0, 0.0)).norm(), 0, 1e-15);
  EXPECT_NEAR((w.velocity[1] - Vec<2>(0.0, 1.0)).norm(), 0, 1e-15);
  EXPECT_NEAR((w.acceleration[0] - Vec<2>(0.0, 2.0)).norm(), 0, 1e-15);
  EXPECT_NEAR((w.acceleration[1] - Vec<2>(-2.0, 0.0)).norm(), 0, 1e-15);

  auto bc3 = makeBoundaryCondition<3>("wall", {{"angularVelocity", {0, 0, 2.0}}, {"centre", {1.0, 1.0, 0.0}}});
  auto w3 = points<3>({Vec<3>(1.0, 0.4, 7)}, {Vec<3>(1.0, 0.5, 7)});
  bc3->setUp(w3);
  EXPECT_NEAR((w3.velocity[0] - Vec<3>(1.0, 0.0, 0.0)).norm(), 0, 1e-15);
  EXPECT_NEAR((w3.acceleration[0] - Vec<3>(0.0, 2.0, 0.0)).norm(), 0, 1e-15);
}

TEST(BoundaryCondition, FreeSlipWallReversesOnlyTheNormalComponent) {
  auto bc = makeBoundaryCondition<2>("slipWall", {});
  // a wall particle outside the circle of radius 1 at 45 degrees: the normal is (1, 1) / sqrt 2
  const double s = std::sqrt(0.5);
  auto w = points<2>({Vec<2>(1.2 * s, 1.2 * s)}, {Vec<2>(s, s)});
  bc->setUp(w);
  const Vec<2> um(0.3, 0.7); // normal part 0.5 sqrt 2 (1, 1) s, tangential part (-0.2, 0.2)
  std::vector<Vec<2>> out(1);
  bc->extendVelocity(w, {um}, out);
  const Vec<2> n(s, s), t(-s, s);
  EXPECT_NEAR(out[0].dot(n), -um.dot(n), 1e-15);
  EXPECT_NEAR(out[0].dot(t), um.dot(t), 1e-15);
}

TEST(BoundaryCondition, RampedLidMovesItsEndColumnsAtHalfSpeed) {
  // ramp w = 0.1 = dx along extent [0, 2]: boundary points at d = dx / 2 move at value / 2, from 3 dx / 2 at value,
  // beyond the ends not at all; without ramp (the control) the quartic profile gives the end column almost nothing
  const std::vector<Vec<2>> at = {Vec<2>(-0.05, 1.0), Vec<2>(0.05, 1.0), Vec<2>(0.15, 1.0), Vec<2>(1.0, 1.0), Vec<2>(1.95, 1.0)};
  auto w = points<2>(at, at);
  makeBoundaryCondition<2>("regularisedLid", {{"value", {3, 0}}, {"extent", {0, 2}}, {"ramp", {0.1}}})->setUp(w);
  EXPECT_EQ(w.velocity[0], Vec<2>::Zero());
  EXPECT_NEAR((w.velocity[1] - Vec<2>(1.5, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((w.velocity[2] - Vec<2>(3, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((w.velocity[3] - Vec<2>(3, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((w.velocity[4] - Vec<2>(1.5, 0)).norm(), 0, 1e-14);
  auto q = points<2>(at, at);
  makeBoundaryCondition<2>("regularisedLid", {{"value", {3, 0}}, {"extent", {0, 2}}})->setUp(q);
  EXPECT_LT(q.velocity[1].norm(), 0.03);
  for (const double bad : {0.0, -0.1, 1.5})
    EXPECT_THROW(makeBoundaryCondition<2>("regularisedLid", {{"value", {3, 0}}, {"extent", {0, 2}}, {"ramp", {bad}}}), UserError);
}

TEST(BoundaryCondition, RegularisedLidVanishesAtItsEndsWithZeroSlope) {
  // U = value 16 s^2 (1 - s)^2 along extent [0, 2]: 0 at both ends (and beyond, clamped), value at the middle
  auto bc = makeBoundaryCondition<2>("regularisedLid", {{"value", {3, 0}}, {"extent", {0, 2}}});
  auto w = points<2>({Vec<2>(-0.1, 1.05), Vec<2>(0.5, 1.05), Vec<2>(1.0, 1.05), Vec<2>(2.1, 1.05)},
                     {Vec<2>(0.0, 1.0), Vec<2>(0.5, 1.0), Vec<2>(1.0, 1.0), Vec<2>(2.0, 1.0)});
  bc->setUp(w);
  EXPECT_EQ(w.velocity[0], Vec<2>::Zero());
  EXPECT_NEAR((w.velocity[1] - Vec<2>(3 * 16 * 0.0625 * 0.5625, 0)).norm(), 0, 1e-15); // s = 1/4
  EXPECT_NEAR((w.velocity[2] - Vec<2>(3, 0)).norm(), 0, 1e-15);
  EXPECT_EQ(w.velocity[3], Vec<2>::Zero());
  std::vector<Vec<2>> out(4);
  bc->extendVelocity(w, std::vector<Vec<2>>(4, Vec<2>(1, 1)), out);
  EXPECT_NEAR((out[2] - Vec<2>(5, -1)).norm(), 0, 1e-15); // 2 U - u_m
  EXPECT_THROW(makeBoundaryCondition<2>("regularisedLid", {{"value", {1, 0}}}), UserError); // no extent
}
