// libFuzzer target on the case loader (sph::loadCase, which also builds the particles) and, for a case that
// loads, on particle generation and field evaluation.
//
// Input: one mode byte, then the text of one case file. A scratch case (a copy of tests/data/cases/base plus
// particle files) is rewritten for every input, and the file chosen by the mode byte is replaced by the input:
//   0 system/controlDict.yaml  1 system/schemes.yaml  2 constant/geometry.yaml  3 constant/physics.yaml
//   4 system/solver.yaml       5 system/sample.yaml
//   6 particles.csv (the geometry imports it)          7 particles.vtp (the geometry imports it)
// Contract: every input loads, or ends in sph::UserErrors / sph::UserError. Anything else (another exception,
// a crash, a sanitizer report, a hang, running out of memory) escapes to libFuzzer and is a finding.
#include "FuzzScratch.hpp"

#include "sph/case/Case.hpp"
#include "sph/case/Geometry.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace {

const char* const kControl = "application: operators\ndimension: 2\nstartTime: 0\nendTime: 1.0\nwriteInterval: 0.5\n"
                             "libs: [FullInverse2]\n";
const char* const kSchemes = "hOverDx: 1.3\nlaplacian: FULL_INVERSE2\noperators:\n  - output: lapF\n"
                             "    model: FULL_INVERSE2\n    kind: laplacian\n    input: f\n";
const char* const kBoxGeometry = "spacing: 0.1\ndomain:\n  min: [0, 0]\n  max: [1, 1]\nregions:\n  - name: water\n"
                                 "    type: box\n    min: [0, 0]\n    max: [1, 1]\n    marker: fluid\n"
                                 "markers:\n  wall:\n    type: wall\n";
std::string fileGeometry(const std::string& file) {
  return "spacing: 0.1\ndomain:\n  min: [0, 0]\n  max: [1, 1]\nregions:\n  - name: cloud\n    type: file\n"
         "    file: " + file + "\n    marker: fluid\nmarkers:\n  wall:\n    type: wall\n";
}
const char* const kPhysics = "density: 1\nfields:\n  f:\n    expression: sin(pi*x)*cos(pi*y)\n  u:\n"
                             "    expression: [y, -x]\n";
const char* const kCsv = "x,y,marker\n0.25,0.25,fluid\n0.75,0.75,0\n";
const char* const kWalls = "x,y,marker\n0.05,0.05,wall\n0.95,0.05,1\n";
const char* const kVtp =
    "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <PolyData>\n"
    "    <Piece NumberOfPoints=\"2\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
    "      <Points>\n        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n"
    "          0.25 0.25 0 0.75 0.75 0\n        </DataArray>\n      </Points>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";

const std::array<const char*, 8> kTargets{"system/controlDict.yaml", "system/schemes.yaml", "constant/geometry.yaml",
                                          "constant/physics.yaml",   "system/solver.yaml",  "system/sample.yaml",
                                          "particles.csv",           "particles.vtp"};

template <int D> void useCase(const sph::Case& c) {
  sph::ParticleCloud<D> cloud = sph::buildParticles<D>(c);
  sph::evaluateFields<D>(c, cloud, c.control.startTime);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const bool limited = (sph::setParticleLimit(1 << 16), true); // keep every input fast
  (void)limited;
  namespace fs = std::filesystem;
  const fs::path dir = sph::fuzz::scratchDirectory() / "case";
  const unsigned mode = data[0] % kTargets.size();
  fs::remove(dir / "system" / "solver.yaml");
  fs::remove(dir / "system" / "sample.yaml");
  sph::fuzz::writeFile(dir / "system" / "controlDict.yaml", kControl);
  sph::fuzz::writeFile(dir / "system" / "schemes.yaml", kSchemes);
  sph::fuzz::writeFile(dir / "constant" / "geometry.yaml",
                       mode == 6 ? fileGeometry("particles.csv") : mode == 7 ? fileGeometry("particles.vtp") : kBoxGeometry);
  sph::fuzz::writeFile(dir / "constant" / "physics.yaml", kPhysics);
  sph::fuzz::writeFile(dir / "particles.csv", kCsv);
  sph::fuzz::writeFile(dir / "walls.csv", kWalls);
  sph::fuzz::writeFile(dir / "particles.vtp", kVtp);
  sph::fuzz::writeFile(dir / kTargets[mode], data + 1, size - 1);
  try {
    const sph::Case c = sph::loadCase(dir.string());
    if (c.dimension() == 2) useCase<2>(c);
    else useCase<3>(c);
  } catch (const sph::UserErrors&) {
  } catch (const sph::UserError&) {
  }
  return 0;
}
