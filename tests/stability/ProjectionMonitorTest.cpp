// Hard case: the downstream lid corner of the Re = 10 000 cavity where it blew up (tests/data/stability/cornerProjection,
// the fluid particles of that state near the corner). With this step's operators the projection leaves the
// divergence D u^n+1 = (I - M / theta) D u^n + ..., M = D ext(-G L^-1) (PressureProjection.cpp), so it damps a
// divergence mode only while the mode's eigenvalue mu of M lies in [0, 2 theta].
//  - At that corner the three wall particles of the corner cell mirror to a point outside the hull of the fluid,
//    and their linear MLS ties extrapolate: weight 7.0 on the nearest fluid particle, Lebesgue constant 13. The
//    projection monitor (ppe.monitorInterval) finds mu = 2.93 there, a multiplier of -3.88 per step, and warns;
//    the run it was taken from blew up within ten steps, its pressure changing sign at every step.
//  - Negative control: the same particles with the ties' Lebesgue constant bounded (wallInterpolationLimit 5)
//    give |multiplier| = 0.985, the value of the near-null modes of a regular lattice (0.988), and no warning.
//  - The monitor changes nothing: the monitored run's step log equals the unmonitored one's.
#include "../support/CaseCopy.hpp"
#include "../support/CsvTable.hpp"
#include "../support/SphRunProcess.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace sph::test;

namespace {

struct MonitoredStep {
  RunResult result;
  CsvTable monitor, log;
};

MonitoredStep runCorner(const std::string& name, const std::string& solverLines, int monitorInterval = 1) {
  const fs::path dir = freshDir("stability", name);
  for (const char* sub : {"system", "constant"})
    fs::copy(kSource / "tests/data/stability/cornerProjection" / sub, dir / sub, fs::copy_options::recursive);
  { std::ofstream(dir / "system/solver.yaml", std::ios::app) << solverLines; }
  EXPECT_TRUE(replaceOnce(dir / "system/solver.yaml", "monitorInterval: 1", "monitorInterval: " + std::to_string(monitorInterval)));
  MonitoredStep m;
  m.result = sphRun("-case '" + dir.string() + "' -threads 1 --no-progress");
  m.monitor = readCsvTable(dir / "postProcessing/projectionMonitor.csv");
  m.log = readCsvTable(dir / "postProcessing/log.csv");
  return m;
}

const std::string kAsMeasured = "", kBounded = "wallInterpolationLimit: 5\n";

} // namespace

TEST(Stability, ExtrapolatingCornerTiesMakeTheProjectionAmplifyADivergenceMode) {
  const MonitoredStep m = runCorner("cornerProjection", kAsMeasured);
  ASSERT_EQ(m.result.exitCode, 0) << m.result.err;
  ASSERT_EQ(m.monitor.rows.size(), 1u);
  const double lambda = m.monitor.column("multiplier")[0], mu = m.monitor.column("mu")[0];
  EXPECT_LT(lambda, -3.0) << "measured -3.88";
  EXPECT_NEAR(mu, 0.6 * (1 - lambda), 1e-5); // mu = theta (1 - lambda), theta = 0.6 (six digits in the CSV)
  EXPECT_GT(mu, 2.5) << "measured 2.93";
  // the mode peaks at the fluid particle nearest the corner, (22.88, 22.94)
  EXPECT_LT(std::hypot(m.monitor.column("x")[0] - 22.88, m.monitor.column("y")[0] - 22.94), 0.5);
  EXPECT_TRUE(contains(m.result.out, "the projection amplifies a divergence mode by -3.")) << m.result.out;
}

TEST(Stability, BoundedCornerTiesKeepTheProjectionDamping) {
  const MonitoredStep m = runCorner("cornerProjectionBounded", kBounded);
  ASSERT_EQ(m.result.exitCode, 0) << m.result.err;
  ASSERT_EQ(m.monitor.rows.size(), 1u);
  const double lambda = m.monitor.column("multiplier")[0];
  EXPECT_LE(std::abs(lambda), 1.0) << "measured 0.985";
  EXPECT_GT(lambda, 0.9); // the near-null modes of M (mu ~ 0), which the projection neither damps nor amplifies
  EXPECT_FALSE(contains(m.result.out, "amplifies")) << m.result.out;
}

TEST(Stability, TheProjectionMonitorDoesNotChangeTheRun) {
  const MonitoredStep on = runCorner("cornerProjectionOn", kAsMeasured);
  const MonitoredStep off = runCorner("cornerProjectionOff", kAsMeasured, 0);
  ASSERT_EQ(on.result.exitCode, 0) << on.result.err;
  ASSERT_EQ(off.result.exitCode, 0) << off.result.err;
  EXPECT_EQ(on.monitor.rows.size(), 1u);
  EXPECT_TRUE(off.monitor.rows.empty());
  ASSERT_EQ(on.log.rows.size(), 1u);
  ASSERT_EQ(off.log.rows.size(), 1u);
  for (const char* column : {"kinetic_energy", "max_speed", "ppe_iterations", "ppe_residual"})
    EXPECT_EQ(on.log.column(column)[0], off.log.column(column)[0]) << column;
}
