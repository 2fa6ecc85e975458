// A shipped cavity case run to t = 100 L/U as a long hard case: bounded and finite (the largest speed below
// maxSpeed, no health-guard stop), ending at t = 100, and its centrelines' deviations from the probes' reference
// printed and returned.
#pragma once
#include "../HardCaseRun.hpp"

#include "../../support/CentrelineDeviation.hpp"

#include <iostream>

namespace sph::test {

struct CavityDeviations {
  Deviation u, v; // of u along x = L/2 and v along y = L/2, divided by U
};

inline CavityDeviations runCavityToT100(const std::string& shipped, const std::string& name, double maxSpeed) {
  const HardCaseRun r = runHardCase(shipped, name, {});
  expectBoundedAndFinite(r, maxSpeed);
  EXPECT_FALSE(r.steps.empty());
  if (!r.steps.empty()) EXPECT_NEAR(r.steps.back().time, 100, 0.01);
  CavityDeviations d{readDeviation(r.dir / "postProcessing/u_vertical_centreline_vs_reference.csv"),
                     readDeviation(r.dir / "postProcessing/v_horizontal_centreline_vs_reference.csv")};
  std::cout << shipped << " to t = 100: u RMS " << d.u.rms << " max " << d.u.max << "; v RMS " << d.v.rms << " max "
            << d.v.max << "\n";
  return d;
}

} // namespace sph::test
