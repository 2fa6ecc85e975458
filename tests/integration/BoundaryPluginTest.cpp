// A boundary condition from a plugin library (plugins/boundary/navierSlip): loading the library adds its model to
// the boundary-condition table, and the model's limits are the built-in walls: slip length 0 is the no-slip wall,
// a very long one the free-slip wall.
#include "sph/boundary/BoundaryConditionTable.hpp"
#include "sph/plugin/PluginLoader.hpp"

#include <gtest/gtest.h>

using namespace sph;

namespace {
// Two wall particles below a wall along y = 0 and one behind a wall along x = 0; u_m the mirror velocities.
WallPoints<2> points() {
  WallPoints<2> w;
  w.particle = {0, 1, 2};
  w.position = {Vec<2>(0.3, -0.05), Vec<2>(0.7, -0.15), Vec<2>(-0.1, 0.5)};
  w.boundaryPoint = {Vec<2>(0.3, 0), Vec<2>(0.7, 0), Vec<2>(0, 0.5)};
  return w;
}
const std::vector<Vec<2>> mirror{Vec<2>(1.0, 0.2), Vec<2>(-0.5, 0.3), Vec<2>(0.25, 2.0)};

std::vector<Vec<2>> extend(const std::string& model, const BoundaryValues& values) {
  auto bc = makeBoundaryCondition<2>(model, values);
  WallPoints<2> w = points();
  bc->setUp(w);
  std::vector<Vec<2>> out(w.size());
  bc->extendVelocity(w, mirror, out);
  return out;
}
} // namespace

TEST(BoundaryPlugin, LoadingTheLibraryAddsItsModel) {
  Registry r;
  PluginLoader loader(r);
  loader.load("NavierSlipWall");
  ASSERT_NE(findBoundaryCondition("navierSlipWall"), nullptr);
  const auto names = markerTypeNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "navierSlipWall"), names.end());
  ASSERT_EQ(findBoundaryCondition("navierSlipWall")->info.parameters.size(), 1u);
  EXPECT_EQ(findBoundaryCondition("navierSlipWall")->info.parameters[0].name, "slipLength");
  loader.load("NavierSlipWall"); // a second load is a no-op, not a second registration
}

TEST(BoundaryPlugin, NavierSlipSpansNoSlipToFreeSlip) {
  Registry r;
  PluginLoader(r).load("NavierSlipWall");
  const auto noSlip = extend("wall", {}), freeSlip = extend("slipWall", {});
  const auto zero = extend("navierSlipWall", {{"slipLength", {0.0}}});
  const auto huge = extend("navierSlipWall", {{"slipLength", {1e12}}});
  const auto some = extend("navierSlipWall", {{"slipLength", {0.1}}});
  for (size_t k = 0; k < mirror.size(); ++k) {
    EXPECT_LT((zero[k] - noSlip[k]).norm(), 1e-15) << k;
    EXPECT_LT((huge[k] - freeSlip[k]).norm(), 1e-10) << k;
    // the mean of wall and mirror values is the wall value lambda / (lambda + d) u_m,t, with no normal part
    const Vec<2> n = (points().position[k] - points().boundaryPoint[k]).normalized();
    const double d = (points().position[k] - points().boundaryPoint[k]).norm();
    const Vec<2> ut = mirror[k] - mirror[k].dot(n) * n;
    EXPECT_LT((0.5 * (some[k] + mirror[k]) - 0.1 / (0.1 + d) * ut).norm(), 1e-15) << k;
  }
}
