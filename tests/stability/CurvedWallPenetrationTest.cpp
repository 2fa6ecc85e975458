// Hard case: fluid thrown at a curved wall. The Taylor-Couette scene at 10 particles across the gap, every fluid
// particle starting with the uniform velocity (3 omega R1, 0), onto the inner cylinder, with a fixed time step
// that moves it 1.2 dx per step. After every step every fluid particle must lie in the annulus. (Measured: the
// projection deflects the flow around the cylinder and no particle crosses; the "domain" module would put one
// back, which tests/unit/StepModuleTest.cpp checks on its own.)
#include "sph/app/IsphCase.hpp"
#include "sph/case/Case.hpp"
#include "sph/case/Geometry.hpp"
#include "sph/solver/IsphSolver.hpp"

#include "../support/CaseCopy.hpp"
#include "../support/StaticRegistry.hpp"

#include <gtest/gtest.h>

using namespace sph;

TEST(Stability, FluidThrownAtACurvedWallStaysOutOfIt) {
  const auto dir = test::caseCopy("taylorCouette", "test-tmp/stability/curvedWall");
  ASSERT_TRUE(test::replaceOnce(dir / "constant/geometry.yaml", "spacing: 0.05", "spacing: 0.1"));
  const Case c = loadCase(dir.string());
  ParticleCloud<2> cloud = buildParticles<2>(c);
  Boundaries<2> walls = caseBoundaries<2>(c, cloud);
  auto& u = cloud.vector("velocity");
  for (Index i = 0; i < cloud.size(); ++i)
    if (walls.modelOf[size_t(i)] < 0) u.row(i) = Eigen::RowVector2d(3.0, 0.0);
  IsphSettings<2> s;
  s.dx = c.spacing();
  s.hOverDx = c.schemes.hOverDx;
  s.viscosity = c.physics.viscosity;
  s.gradient = c.schemes.gradient.value;
  s.domain = domainBox<2>(c);
  s.parameters.set("ppe.tolerance", 1e-6);
  s.parameters.set("referenceVelocity", 3.0);
  s.dtFixed = 0.04; // 1.2 dx per step at speed 3: some particles jump through the wall within one step
  IsphSolver<2> solver(staticRegistry(), s, cloud, std::move(walls));
  Index crossings = 0;
  for (int step = 0; step < 20; ++step) {
    crossings += solver.step().wallReflections;
    double rmin = 1e300, rmax = 0;
    for (Index i = 0; i < cloud.size(); ++i)
      if (solver.isFluid()[size_t(i)]) {
        rmin = std::min(rmin, cloud.x(i).norm());
        rmax = std::max(rmax, cloud.x(i).norm());
      }
    ASSERT_GE(rmin, 1.0) << "step " << step + 1;
    ASSERT_LE(rmax, 2.0) << "step " << step + 1;
  }
  std::cout << "crossings put back: " << crossings << "\n";
}
