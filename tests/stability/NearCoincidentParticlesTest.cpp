// Hard case 4: near-coincident particles. The Re 100 cavity with one more fluid particle, from a particle file,
// next to the lattice particle at (0.51, 0.51), run to t = 0.5 L/U:
//  - 1e-9 dx apart: the loader refuses it (closer than its 1e-6 dx coincidence tolerance) with one line naming
//    the file, line and column, the region it coincides with and the distance; no step is run;
//  - 1e-5 dx apart (above the tolerance, so accepted): the solver takes it, the run stays bounded and finite, and
//    shifting separates the pair (the closest two fluid particles at the end are more than 0.3 dx apart;
//    measured 0.66 dx).
#include "HardCaseRun.hpp"

#include <array>

using namespace sph::test;

namespace {

// Smallest distance between two fluid (marker 0) particles of a VTK file, in units of `dx`.
double closestPairOverDx(const fs::path& vtp, double dx) {
  const vtkSmartPointer<vtkPolyData> d = readVtp(vtp);
  vtkDataArray* marker = d->GetPointData()->GetArray("marker");
  std::vector<std::array<double, 3>> x;
  for (vtkIdType i = 0; i < d->GetNumberOfPoints(); ++i)
    if (!marker || marker->GetComponent(i, 0) == 0) {
      x.emplace_back();
      d->GetPoint(i, x.back().data());
    }
  double best = INFINITY;
  for (size_t i = 0; i < x.size(); ++i)
    for (size_t j = i + 1; j < x.size(); ++j)
      best = std::min(best, std::hypot(x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]));
  return best / dx;
}

// The cavity with a twin of the lattice particle at (0.51, 0.51) at x = `twinX` (dx = 0.02).
HardCaseRun cavityWithTwin(const std::string& name, const std::string& twinX) {
  return runHardCase("lidDrivenCavityRe100", name,
                     {{"system/controlDict.yaml", {{"endTime", "endTime: 0.5"}, {"writeInterval", "writeInterval: 0.5"}}}},
                     [&](const fs::path& dir) {
                       std::ofstream(dir / "constant/twin.csv") << "x,y\n" << twinX << ",0.51\n";
                       ASSERT_TRUE(replaceOnce(dir / "constant/geometry.yaml", "marker: fluid}\n",
                                               "marker: fluid}\n  - {name: twin, type: file, file: constant/twin.csv, marker: fluid}\n"));
                     });
}

} // namespace

TEST(Stability, ParticlesOneNanoSpacingApartAreRefusedByTheLoader) {
  const HardCaseRun r = cavityWithTwin("nearCoincident1e-9", "0.51000000002"); // 2e-11 = 1e-9 dx
  const std::string& e = r.result.err;
  EXPECT_EQ(r.result.exitCode, 1) << r.result.out;
  EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 1) << e;
  EXPECT_TRUE(contains(e, "constant/twin.csv:2:1: geometry.regions[3].file: particle (0.51, 0.51) coincides with a "
                          "particle of region 'fluid': distance 2e-11 < 1e-06 dx")) << e;
  EXPECT_TRUE(r.steps.empty()); // refused before the first step
}

TEST(Stability, ParticlesJustAboveTheCoincidenceToleranceRunBoundedAndSeparate) {
  const HardCaseRun r = cavityWithTwin("nearCoincident1e-5", "0.5100002"); // 2e-7 = 1e-5 dx
  expectBoundedAndFinite(r, 1.5);
  EXPECT_TRUE(contains(r.result.out, "3137 particles (2501 fluid")) << r.result.out;
  const fs::path last = lastVtp(r.dir);
  ASSERT_FALSE(last.empty());
  const double closest = closestPairOverDx(last, 0.02);
  std::cout << "closest fluid pair at t = 0.5: " << closest << " dx\n";
  EXPECT_GT(closest, 0.3);
}
