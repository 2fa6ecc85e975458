// Probes: time series of system/sample.yaml `probes` in <case>/postProcessing/probes.csv, one row per sampling time
// (every step, or every `interval` of simulation time), columns time, then the point probes, then the fronts.
//   point: a field's value at a point by the line probes' MLS fit over all particles (LineSampler), wall
//          particles included, so a point on a wall surface reads the wall's pressure (a dam break's impact);
//   front: the farthest fluid particle along a line, max_i (x_i - start) . d over the fluid particles within
//          `width` of the line, plus dx/2 (the edge of its volume: at t = 0 a column's front is its face); empty
//          when no fluid particle is near the line.
#pragma once
#include "sph/case/Case.hpp"

#include <fstream>
#include <optional>

namespace sph {

template <int D> class Probes {
public:
  Probes(const Case& c, double h);
  bool empty() const { return settings_.empty(); }
  // The problems of fields the cloud does not have (checked before the run).
  std::vector<UserError> fieldProblems(const ParticleCloud<D>& cloud) const;
  // Opens the file: a new one, or (restart) the old one without its rows after time `resumeTime`.
  void open(std::optional<double> resumeTime);
  // Writes a row at time t if one is due.
  void sample(double t, const ParticleCloud<D>& cloud, const std::vector<char>& isFluid);
  // The fronts' values for this cloud (in the order of the settings).
  std::vector<double> fronts(const ParticleCloud<D>& cloud, const std::vector<char>& isFluid) const;

private:
  const Case& case_;
  ProbeSettings settings_;
  std::vector<Vec<D>> points_; // the point probes' positions
  double h_, dx_, next_ = -1e300;
  std::ofstream out_;
};

} // namespace sph
