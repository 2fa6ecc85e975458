// readStepLog(file): postProcessing/log.csv of an isph run (one row per step) read back as numbers, for tests
// that assert on the course of a run (largest speed, final kinetic energy, every value finite).
#pragma once
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace sph::test {

struct StepRow {
  double step = 0, time = 0, dt = 0, kineticEnergy = 0, maxSpeed = 0, ppeIterations = 0, ppeResidual = 0,
         illConditionedRows = 0;
  bool finite() const {
    for (double v : {time, dt, kineticEnergy, maxSpeed, ppeResidual})
      if (!std::isfinite(v)) return false;
    return true;
  }
};

// Columns: step,time,dt,kinetic_energy,max_speed,ppe_iterations,ppe_residual,ill_conditioned_rows,... ("nan"
// and "inf" read as such).
inline std::vector<StepRow> readStepLog(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<StepRow> rows;
  std::string line;
  std::getline(in, line); // header
  while (std::getline(in, line)) {
    std::stringstream s(line);
    double f[8] = {};
    std::string cell;
    for (double& x : f) {
      std::getline(s, cell, ',');
      x = std::strtod(cell.c_str(), nullptr);
    }
    rows.push_back({f[0], f[1], f[2], f[3], f[4], f[5], f[6], f[7]});
  }
  return rows;
}

inline double maxSpeedOf(const std::vector<StepRow>& rows) {
  double m = 0;
  for (const auto& r : rows) m = std::isfinite(r.maxSpeed) ? std::max(m, r.maxSpeed) : INFINITY;
  return m;
}

inline bool allFinite(const std::vector<StepRow>& rows) {
  for (const auto& r : rows)
    if (!r.finite()) return false;
  return true;
}

} // namespace sph::test
