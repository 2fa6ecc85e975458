// LineSampler: OpenFOAM "sample"-style line probes with optional reference data.
//
// Each line is sampled at `points` equally spaced points by linear-consistent MLS interpolation over all
// particles (walls carry their no-slip extension, so values next to a wall are consistent with it), and written
// to <case>/postProcessing/sample/<time>/<name>.csv (columns: s,x,y[,z],value). A line with a reference file
// (two columns: coordinate along `axis`, value) is also evaluated at the reference coordinates; the deviation
// divided by a velocity scale is summarised as RMS and maximum (compare()).
#pragma once
#include "sph/case/Case.hpp"

namespace sph {

struct LineDeviation {
  std::string name;
  double rms = 0, max = 0; // |value - reference| / scale
  int points = 0;
};

template <int D> class LineSampler {
public:
  LineSampler(const Case& c, double h);
  // Write every line's samples for this time; returns the folder written.
  std::string write(double time, const ParticleCloud<D>& cloud) const;
  // Compare against reference data (lines that have one); writes <name>_vs_reference.csv and returns deviations.
  std::vector<LineDeviation> compare(const ParticleCloud<D>& cloud, double scale) const;
  bool empty() const { return lines_.empty(); }

private:
  Eigen::VectorXd sample(const ParticleCloud<D>& cloud, const SampleLine& l, const std::vector<Vec<D>>& pts) const;
  const Case& case_;
  std::vector<SampleLine> lines_;
  double h_;
};

} // namespace sph
