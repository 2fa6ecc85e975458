// libFuzzer target on the particle-file reader (sph::readParticleFile: CSV, or VTP through VTK's XML reader)
// followed by the coincident-particle search on what it read.
//
// Input: one mode byte, then the file contents. Mode bit 0: dimension (0 -> 2D, 1 -> 3D); bit 1: format
// (0 -> .csv, 1 -> .vtp). Options as a case would pass them: domain [0, 1]^D, markers fluid = 0, wall = 1.
// Contract: the reader returns particles or appends sph::UserError entries (or throws one); anything else
// escapes to libFuzzer and is a finding.
#include "FuzzScratch.hpp"

#include "sph/formats/ParticleFile.hpp"
#include "sph/neighbours/CoincidentParticles.hpp"

#include <cstddef>
#include <cstdint>

namespace {

template <int D> void readAndCheck(const std::string& path) {
  sph::ParticleFileOptions options;
  options.defaultVolume = 0.01;
  options.markers = {{"fluid", 0}, {"wall", 1}};
  options.lo.assign(D, 0.0);
  options.hi.assign(D, 1.0);
  options.key = "geometry.regions[0].file";
  std::vector<sph::UserError> errors;
  std::vector<int> lines;
  const sph::ParticleCloud<D> cloud = sph::readParticleFile<D>(path, options, errors, &lines);
  if (!errors.empty()) return;
  if (lines.size() != size_t(cloud.size())) __builtin_trap(); // one line entry per particle
  std::vector<sph::Vec<D>> x(size_t(cloud.size()));
  for (sph::Index i = 0; i < cloud.size(); ++i) x[size_t(i)] = cloud.x(i);
  sph::Box<D> box;
  box.periodic.fill(true);
  sph::findCoincidentParticles<D>(x, box, 1e-6 * 0.1);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const bool threeD = data[0] & 1, vtp = data[0] & 2;
  const std::string path = (sph::fuzz::scratchDirectory() / (vtp ? "particles.vtp" : "particles.csv")).string();
  sph::fuzz::writeFile(path, data + 1, size - 1);
  try {
    if (threeD) readAndCheck<3>(path);
    else readAndCheck<2>(path);
  } catch (const sph::UserError&) {
  }
  return 0;
}
