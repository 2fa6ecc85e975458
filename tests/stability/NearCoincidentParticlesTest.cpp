// Hard case 4: near-coincident particles. The Re 100 cavity with one more fluid particle, from a particle file,
// 1e-9 dx from the lattice particle at (0.51, 0.51), run to t = 0.5 L/U. Two outcomes are acceptable, and the
// test asserts whichever the loader chooses, strictly:
//  - the loader refuses it: exit 1, one line that names the coincident particles (the reliability-input branch
//    refuses particles closer than 1e-6 dx);
//  - the loader accepts it (main at the time of writing): the run stays bounded and finite, and shifting
//    separates the pair (the closest two fluid particles at the end are more than 0.3 dx apart; measured 0.66).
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

} // namespace

TEST(Stability, ParticlesOneNanoSpacingApartAreRefusedOrSeparatedWithFiniteResults) {
  const HardCaseRun r = runHardCase(
      "lidDrivenCavityRe100", "nearCoincident",
      {{"system/controlDict.yaml", {{"endTime", "endTime: 0.5"}, {"writeInterval", "writeInterval: 0.5"}}}},
      [](const fs::path& dir) {
        std::ofstream(dir / "constant/twin.csv") << "x,y\n0.51000000002,0.51\n"; // 2e-11 = 1e-9 dx from (0.51, 0.51)
        ASSERT_TRUE(replaceOnce(dir / "constant/geometry.yaml", "marker: fluid}\n",
                                "marker: fluid}\n  - {name: twin, type: file, file: constant/twin.csv, marker: fluid}\n"));
      });
  if (r.result.exitCode == 1) {
    std::cout << "outcome: refused by the loader\n";
    EXPECT_EQ(std::count(r.result.err.begin(), r.result.err.end(), '\n'), 1) << r.result.err;
    EXPECT_TRUE(contains(r.result.err, "coincident")) << r.result.err;
    EXPECT_TRUE(contains(r.result.err, "twin.csv")) << r.result.err;
    EXPECT_TRUE(r.steps.empty()); // refused before the first step
    return;
  }
  std::cout << "outcome: accepted, run to the end\n";
  expectBoundedAndFinite(r, 1.5);
  EXPECT_TRUE(contains(r.result.out, "3137 particles (2501 fluid")) << r.result.out;
  const double closest = closestPairOverDx(lastVtp(r.dir), 0.02);
  std::cout << "closest fluid pair at t = 0.5: " << closest << " dx\n";
  EXPECT_GT(closest, 0.3);
}
