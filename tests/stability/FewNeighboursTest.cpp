// Hard case 3: particles with fewer neighbours than a second-order local system needs ((D+1)(D+2)/2 = 6 in 2D).
//  - ISPH: the Re 100 cavity with h/dx = 0.7 (support radius 1.4 dx: 4 neighbours per particle on the lattice)
//    is refused by the health guard at its first step, naming the neighbour count and its bounds, with the
//    hint to raise h/dx (not to shrink the time step).
//  - Operators: operatorDemo (100 x 100 on [0, 2]^2) with three stray particles far from the cloud, one alone
//    and a pair 0.01 apart, i.e. 0 and 1 neighbours: FULL_INVERSE2 flags them and takes its fallback, the
//    corrected gradient flags them too, and every value written stays finite.
#include "HardCaseRun.hpp"

using namespace sph::test;

TEST(Stability, IsphWithTooFewNeighboursIsRefusedNamingTheNeighbourCount) {
  const HardCaseRun r = runHardCase("lidDrivenCavityRe100", "fewNeighboursIsph",
                                    {{"system/controlDict.yaml", {{"endTime", "endTime: 0.1"}}},
                                     {"system/schemes.yaml", {{"hOverDx", "hOverDx: 0.7"}}}});
  EXPECT_EQ(expectGuardStop(r, "neighbour count"), 1);
  EXPECT_TRUE(contains(r.result.err, ", 4 neighbours, bounds [6, ")) << r.result.err;
  EXPECT_TRUE(contains(r.result.err, "and 2499 more")) << r.result.err; // every one of the 2500 fluid particles
  EXPECT_TRUE(contains(r.result.err, "raise schemes.hOverDx")) << r.result.err;
}

namespace {

// The line of `text` that contains `part` (empty if none).
std::string lineWith(const std::string& text, const std::string& part) {
  const auto at = text.find(part);
  if (at == std::string::npos) return {};
  const auto b = text.rfind('\n', at), e = text.find('\n', at);
  return text.substr(b == std::string::npos ? 0 : b + 1, e == std::string::npos ? std::string::npos : e - (b == std::string::npos ? 0 : b + 1));
}

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

} // namespace

TEST(Stability, OperatorsOnIsolatedParticlesUseTheFallbackAndStayFinite) {
  const HardCaseRun r = runHardCase("operatorDemo", "isolatedParticlesOperators", {}, [](const fs::path& dir) {
    const fs::path geometry = dir / "constant/geometry.yaml";
    ASSERT_TRUE(replaceOnce(geometry, "  max: [2, 2]\nregions:", "  max: [3, 3]\nregions:")); // room for the strays
    std::ofstream(dir / "constant/strays.csv") << "x,y\n2.8,2.8\n2.5,2.9\n2.51,2.9\n";
    std::ofstream(geometry, std::ios::app) << "  - {name: strays, type: file, file: constant/strays.csv, marker: fluid}\n";
  });
  ASSERT_EQ(r.result.exitCode, 0) << r.result.err;
  EXPECT_TRUE(contains(r.result.out, "particles: 10003 ")) << r.result.out;
  // measured: 398 rows flagged (the cloud's outermost layer, as in operatorDemo, and the strays); the three strays,
  // with no usable local system, take the fallback
  const std::string laplacian = lineWith(r.result.out, "lap_phi = FULL_INVERSE2 laplacian(phi): build");
  EXPECT_TRUE(endsWith(laplacian, ", ill-conditioned rows 398, fallback rows 3")) << laplacian;
  const std::string gradient = lineWith(r.result.out, "grad_phi = CORRECTED_GRADIENT gradient(phi): build");
  EXPECT_TRUE(endsWith(gradient, ", ill-conditioned rows 3")) << gradient;
  const fs::path vtp = lastVtp(r.dir);
  ASSERT_FALSE(vtp.empty());
  EXPECT_TRUE(vtpAllFinite(vtp)) << vtp;
}
