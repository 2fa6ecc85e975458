// readDeviation(file): RMS and max |deviation| of a postProcessing/<line>_vs_reference.csv (last column), the
// figures the cavity tests compare with Ghia et al. (1982).
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

namespace sph::test {

struct Deviation {
  double rms = 0, max = 0;
};

inline Deviation readDeviation(const std::filesystem::path& file) {
  std::ifstream in(file);
  EXPECT_TRUE(in.good()) << file;
  std::string line;
  std::getline(in, line);
  Deviation d;
  int n = 0;
  while (std::getline(in, line)) {
    const double e = std::stod(line.substr(line.rfind(',') + 1));
    d.rms += e * e;
    d.max = std::max(d.max, std::abs(e));
    ++n;
  }
  d.rms = n ? std::sqrt(d.rms / n) : 1e300;
  return d;
}

} // namespace sph::test
