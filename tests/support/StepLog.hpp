// readStepLog(file): postProcessing/log.csv of an isph run (one row per step) read back as numbers, for tests
// that assert on the course of a run (largest speed, final kinetic energy, every value finite); volumeDrift(case)
// for a free-surface run's fluid volume.
#pragma once
#include "CsvTable.hpp"

#include <algorithm>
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

// The fluid_volume column of a case's log.csv (free-surface runs): its largest relative change from the first step
// (infinity without the column's values).
inline double volumeDrift(const std::filesystem::path& caseDir) {
  const auto v = readCsvTable(caseDir / "postProcessing" / "log.csv").column("fluid_volume");
  double drift = 0;
  for (double x : v) drift = std::max(drift, std::abs(x / v.front() - 1));
  return v.empty() ? INFINITY : drift;
}

} // namespace sph::test
