// Regression cases of the ISPH solver against reference data (ctest label `regression`).
//
// Each test copies a shipped case into the build tree, runs it through the same code path as
// `sphRun -case DIR` (loadCase + runIsphCase), and checks the figures the case README promises:
//  - lid-driven cavity Re = 100, 50 x 50: centreline deviation from Ghia et al. (1982);
//  - Poiseuille flow: steady profile against the analytic parabola (< 1 % of the maximum velocity);
//  - Taylor-Green vortices: kinetic-energy decay rate against exp(-16 pi^2 nu t) (< 1 %).
#include "sph/io/Case.hpp"
#include "sph/solver/IsphCase.hpp"

#include "../support/CaseCopy.hpp"
#include "../support/StaticRegistry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

namespace fs = std::filesystem;
using namespace sph;

namespace {

const Registry& registry() { return staticRegistry(); }

fs::path freshCopy(const std::string& name, const std::string& endTime = "") {
  test::CaseOverrides o;
  if (!endTime.empty()) o["system/controlDict.yaml"]["endTime"] = "endTime: " + endTime;
  return test::caseCopy(name, "regression/" + name, o);
}

struct Deviation {
  double rms = 0, max = 0;
};
Deviation readDeviation(const fs::path& file) {
  std::ifstream in(file);
  EXPECT_TRUE(in.good()) << file;
  std::string line;
  std::getline(in, line);
  Deviation d;
  int n = 0;
  while (std::getline(in, line)) {
    const double e = std::stod(line.substr(line.rfind(',') + 1));
    d.rms += e * e;
    d.max = std::max(d.max, std::abs(e));
    ++n;
  }
  d.rms = n ? std::sqrt(d.rms / n) : 1e300;
  return d;
}

void runCase(const fs::path& dir) {
  const Case c = loadCase(dir.string());
  std::ostringstream log;
  RunOptions o;
  o.progress = false;
  o.log = &log;
  runIsphCase(c, registry(), o);
  std::cout << log.str();
}

} // namespace

TEST(Regression, LidDrivenCavityRe100MatchesGhia) {
  const auto dir = freshCopy("lidDrivenCavityRe100");
  runCase(dir);
  const auto u = readDeviation(dir / "postProcessing/u_vertical_centreline_vs_reference.csv");
  const auto v = readDeviation(dir / "postProcessing/v_horizontal_centreline_vs_reference.csv");
  std::cout << "Re100: u RMS " << u.rms << " max " << u.max << "; v RMS " << v.rms << " max " << v.max << "\n";
  EXPECT_LT(u.rms, SPH_RE100_RMS);
  EXPECT_LT(v.rms, SPH_RE100_RMS);
  EXPECT_LT(u.max, SPH_RE100_MAX);
  EXPECT_LT(v.max, SPH_RE100_MAX);
}

TEST(Regression, PoiseuilleProfileWithinOnePercent) {
  const auto dir = freshCopy("poiseuille");
  runCase(dir);
  const auto d = readDeviation(dir / "postProcessing/u_profile_vs_reference.csv");
  std::cout << "Poiseuille: RMS " << d.rms << " max " << d.max << " (of u_max = 1)\n";
  EXPECT_LT(d.max, 0.01);
}

TEST(Regression, TaylorGreenDecayRateWithinOnePercent) {
  const auto dir = freshCopy("taylorGreen");
  runCase(dir);
  // least-squares slope of log(KE) against t over the whole run
  std::ifstream in(dir / "postProcessing/log.csv");
  std::string line;
  std::getline(in, line);
  double st = 0, sl = 0, stt = 0, stl = 0;
  int n = 0;
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string f[4];
    for (auto& x : f) std::getline(s, x, ',');
    const double t = std::stod(f[1]), ke = std::stod(f[3]);
    st += t; sl += std::log(ke); stt += t * t; stl += t * std::log(ke);
    ++n;
  }
  const double slope = (n * stl - st * sl) / (n * stt - st * st);
  const double exact = -16 * std::numbers::pi * std::numbers::pi * 0.01;
  std::cout << "Taylor-Green: decay rate " << -slope << ", exact " << -exact << ", error "
            << 100 * std::abs(slope / exact - 1) << " %\n";
  EXPECT_LT(std::abs(slope / exact - 1), 0.01);
}
