// The Re = 10 000 cavity of the stability suite: the shipped Re 1000 case (100 x 100 particles, L = 100 cm,
// U = 100 cm/s) with nu = 1 cm^2/s, no steady-state stop, checkpoints every 5 L/U (a long run can be continued
// with --restart), and no Ghia comparison (the case's reference data are Re 1000's).
#pragma once
#include "../support/CaseCopy.hpp"

#include <algorithm>
#include <filesystem>
#include <string>

namespace sph::test {

inline constexpr double kRe10000LidSpeed = 100;

inline CaseOverrides re10000Overrides(double endTime) {
  const std::string t = std::to_string(endTime);
  return {{"constant/physics.yaml", {{"viscosity", "viscosity: 1    # Re = U L / nu = 10000"}}},
          {"system/solver.yaml", {{"steadyStateTolerance", "steadyStateTolerance: 0"}}},
          {"system/controlDict.yaml",
           {{"endTime", "endTime: " + t},
            {"writeInterval", "writeInterval: " + std::to_string(std::min(endTime, 5.0))},
            // the shipped case has a checkpoint line of its own: replaced, not repeated (a duplicate key is an error)
            {"checkpoint", "checkpoint: {interval: " + std::to_string(std::min(endTime, 5.0)) + ", keep: 2}"}}}};
}

inline void dropSampleLines(const std::filesystem::path& dir) { std::filesystem::remove(dir / "system/sample.yaml"); }

} // namespace sph::test
