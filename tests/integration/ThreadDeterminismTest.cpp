// Results do not depend on the thread count: the Re = 100 cavity (walls, shifting, FULL_INVERSE2 PPE) run for
// 20 steps on 1 and on 2 OpenMP threads writes byte-identical VTK files. Every parallel loop gives each particle
// a fixed summation order, and the PPE solve's reductions are serial (ctest label `integration`).
#include "sph/case/Case.hpp"
#include "sph/app/IsphCase.hpp"

#include "../support/CaseCopy.hpp"
#include "../support/StaticRegistry.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using namespace sph;

namespace {

std::string runAndReadLastVtp(const std::string& preconditioner, int threads) {
  const fs::path dir = test::caseCopy("lidDrivenCavityRe100", "determinism/" + preconditioner + std::to_string(threads),
                                      {{"system/controlDict.yaml", {{"endTime", "endTime: 0.104"}, {"writeInterval", "writeInterval: 0.104"}}},
                                       {"system/solver.yaml", {{"ppe", "ppe:\n  preconditioner: " + preconditioner}}}});
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  std::ostringstream log;
  RunOptions o;
  o.progress = false;
  o.log = &log;
  runIsphCase(loadCase(dir.string()), staticRegistry(), o);
  omp_set_num_threads(saved);
  fs::path last;
  for (const auto& e : fs::directory_iterator(dir / "VTK"))
    if (e.path().extension() == ".vtp" && e.path().filename().string() > last.filename().string()) last = e.path();
  EXPECT_FALSE(last.empty()) << log.str();
  std::ifstream in(last, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

} // namespace

class ThreadDeterminism : public ::testing::TestWithParam<std::string> {};

TEST_P(ThreadDeterminism, CavityStepsAreBitIdenticalOnOneAndTwoThreads) {
  const std::string one = runAndReadLastVtp(GetParam(), 1), two = runAndReadLastVtp(GetParam(), 2);
  ASSERT_GT(one.size(), 1000u);
  EXPECT_TRUE(one == two) << "VTK output differs between 1 and 2 threads";
}

INSTANTIATE_TEST_SUITE_P(Preconditioners, ThreadDeterminism, ::testing::Values("ilu0", "ilut", "amg"));
