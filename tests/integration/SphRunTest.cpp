// sphRun end to end: the built executable on real case directories. A good case (cases/operatorDemo, copied to
// a temporary directory) runs and writes a .pvd + .vtp that VTK's own reader opens with the expected arrays;
// every kind of bad input (typo in a key, wrong type, unknown model, missing plugin, unknown field) exits 1 with
// a `file:line:col: key:` message; --validate and --list-plugins.
#include "../support/SphRunProcess.hpp"
#include "sph/plugin/PluginApi.hpp"

#include <gtest/gtest.h>

#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace sph::test;

namespace {

using Result = RunResult;

fs::path dataCase(const std::string& name) { return kSource / "tests" / "data" / "cases" / name; }

// A copy of `from` at test-tmp/SphRunTest/<name> (runs write VTK/ and postProcessing/ into the case).
fs::path copyCase(const fs::path& from, const std::string& name) {
  const fs::path d = freshDir("SphRunTest", name);
  fs::copy(from, d, fs::copy_options::recursive);
  return d;
}

Result runCase(const fs::path& dir, const std::string& extra = "") { return sphRun("-case '" + dir.string() + "' " + extra); }

vtkSmartPointer<vtkPolyData> readVtp(const fs::path& p) {
  auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  reader->SetFileName(p.string().c_str());
  reader->Update();
  return reader->GetOutput();
}

} // namespace

TEST(SphRun, OperatorDemoRunsAndWritesVtk) {
  ASSERT_TRUE(fs::exists(kSphRun)) << kSphRun;
  const fs::path dir = copyCase(kSource / "cases" / "operatorDemo", "operatorDemo");
  const Result r = runCase(dir, "-threads 2 --no-progress");
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_TRUE(contains(r.out, "particles: 10000")) << r.out;
  EXPECT_TRUE(contains(r.out, "lap_phi = FULL_INVERSE2 laplacian(phi)")) << r.out;
  EXPECT_TRUE(fs::exists(dir / "postProcessing" / "resolvedConfig.yaml"));

  const fs::path pvd = dir / "VTK" / "operatorDemo.pvd";
  const fs::path vtp = dir / "VTK" / "operatorDemo_000000.vtp";
  ASSERT_TRUE(fs::exists(pvd)) << r.out;
  ASSERT_TRUE(fs::exists(vtp)) << r.out;
  EXPECT_TRUE(contains(readText(pvd), "operatorDemo_000000.vtp")) << readText(pvd);

  const auto poly = readVtp(vtp);
  ASSERT_EQ(poly->GetNumberOfPoints(), 10000);
  vtkPointData* pd = poly->GetPointData();
  for (const char* name : {"phi", "phi_interp", "grad_phi", "grad_phi_sph", "lap_phi", "lap_exact", "grad_exact", "marker",
                           "volume"})
    EXPECT_NE(pd->GetArray(name), nullptr) << name;
  vtkDataArray* phi = pd->GetArray("phi");
  vtkDataArray* grad = pd->GetArray("grad_phi");
  vtkDataArray* lap = pd->GetArray("lap_phi");
  vtkDataArray* lapExact = pd->GetArray("lap_exact");
  ASSERT_TRUE(phi && grad && lap && lapExact);
  EXPECT_EQ(phi->GetNumberOfComponents(), 1);
  EXPECT_EQ(grad->GetNumberOfComponents(), 3); // vectors are written with 3 components
  // The values are the operators' results: compare with the exact derivatives away from the boundary.
  const double pi = std::numbers::pi;
  double maxGradErr = 0, maxLapErr = 0;
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) {
    double x[3];
    poly->GetPoint(i, x);
    EXPECT_NEAR(phi->GetTuple1(i), std::sin(pi * x[0]) * std::sin(pi * x[1]), 1e-12);
    if (x[0] < 0.2 || x[0] > 1.8 || x[1] < 0.2 || x[1] > 1.8) continue;
    maxGradErr = std::max(maxGradErr, std::abs(grad->GetComponent(i, 0) - pi * std::cos(pi * x[0]) * std::sin(pi * x[1])));
    maxLapErr = std::max(maxLapErr, std::abs(lap->GetTuple1(i) - lapExact->GetTuple1(i)));
  }
  EXPECT_LT(maxGradErr, 0.01 * pi);
  EXPECT_LT(maxLapErr, 0.01 * 2 * pi * pi);
}

TEST(SphRun, HessianAndVectorLaplacianOutputs) {
  const fs::path dir = copyCase(dataCase("base"), "hessian");
  writeText(dir / "system" / "schemes.yaml",
            "operators:\n"
            "  - {output: hess, model: FULL_INVERSE2_HESSIAN, kind: hessian, input: f}\n"
            "  - {output: lapU, model: FULL_INVERSE2, kind: laplacian, input: u}\n"
            "  - {output: lapDxx, model: NORMAL, kind: laplacian, input: hess_dxx}\n");
  const Result r = runCase(dir);
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  const auto poly = readVtp(dir / "VTK" / "hessian_000000.vtp");
  vtkPointData* pd = poly->GetPointData();
  for (const char* name : {"hess_dxx", "hess_dyy", "hess_dxy", "lapDxx"}) {
    ASSERT_NE(pd->GetArray(name), nullptr) << name;
    EXPECT_EQ(pd->GetArray(name)->GetNumberOfComponents(), 1) << name;
  }
  ASSERT_NE(pd->GetArray("lapU"), nullptr);
  EXPECT_EQ(pd->GetArray("lapU")->GetNumberOfComponents(), 3);
  // u = (y, -x) is linear: its Laplacian is zero to round-off with a second-order consistent model.
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) EXPECT_NEAR(pd->GetArray("lapU")->GetComponent(i, 0), 0.0, 1e-8);
}

// A hessian task with a diffusivity also writes <output>_anisotropic = K : H; a diffusivity of the wrong length or
// on another kind is refused at its line.
TEST(SphRun, HessianTaskWithADiffusivityWritesKContractedWithH) {
  const fs::path dir = copyCase(dataCase("base"), "anisotropic");
  writeText(dir / "system" / "schemes.yaml",
            "operators:\n"
            "  - {output: hess, model: FULL_INVERSE2_HESSIAN, kind: hessian, input: f, diffusivity: [0.6, 0.6, -0.4]}\n");
  const Result r = runCase(dir);
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  const auto poly = readVtp(dir / "VTK" / "anisotropic_000000.vtp");
  vtkPointData* pd = poly->GetPointData();
  for (const char* name : {"hess_dxx", "hess_dyy", "hess_dxy", "hess_anisotropic"}) ASSERT_NE(pd->GetArray(name), nullptr) << name;
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) {
    const double h[3] = {pd->GetArray("hess_dxx")->GetComponent(i, 0), pd->GetArray("hess_dyy")->GetComponent(i, 0),
                         pd->GetArray("hess_dxy")->GetComponent(i, 0)};
    EXPECT_NEAR(pd->GetArray("hess_anisotropic")->GetComponent(i, 0), 0.6 * h[0] + 0.6 * h[1] - 0.8 * h[2], 1e-9 * (1 + std::abs(h[0])));
  }
  writeText(dir / "system" / "schemes.yaml",
            "operators:\n"
            "  - {output: hess, model: FULL_INVERSE2_HESSIAN, kind: hessian, input: f, diffusivity: [0.6, 0.6]}\n"
            "  - {output: lap, model: FULL_INVERSE2, kind: laplacian, input: f, diffusivity: [1, 1, 0]}\n");
  const Result bad = runCase(dir);
  EXPECT_EQ(bad.exitCode, 1);
  EXPECT_TRUE(contains(bad.err, "schemes.yaml:2:")) << bad.err;
  EXPECT_TRUE(contains(bad.err, "diffusivity needs 3 numbers in 2D")) << bad.err;
  EXPECT_TRUE(contains(bad.err, "schemes.yaml:3:")) << bad.err;
  EXPECT_TRUE(contains(bad.err, "diffusivity applies to hessian tasks only")) << bad.err;
}

TEST(SphRun, TypoInKeyIsReportedWithLine) {
  const Result r = runCase(dataCase("unknownKey"));
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_TRUE(contains(r.err, "/system/controlDict.yaml:4:1: controlDict.endTme: unknown key 'endTme', did you mean 'endTime'?"))
      << r.err;
  EXPECT_TRUE(contains(r.err, "(valid: application, dimension,")) << r.err;
}

TEST(SphRun, WrongTypeIsReportedWithLine) {
  const Result r = runCase(dataCase("wrongType"));
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_TRUE(contains(r.err, "/system/controlDict.yaml:5:16: controlDict.writeInterval: expected a number, got 'abc'")) << r.err;
}

TEST(SphRun, UnknownModelNamesAreAllReported) {
  const Result r = runCase(dataCase("unknownModel"));
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_TRUE(contains(r.err, "/system/schemes.yaml:2:12: schemes.laplacian: unknown laplacian 'fullInvrse'")) << r.err;
  EXPECT_TRUE(contains(r.err, "(valid: ")) << r.err;
  EXPECT_TRUE(contains(r.err, "FULL_INVERSE2")) << r.err;
  EXPECT_TRUE(contains(r.err, "/system/schemes.yaml:5:12: schemes.operators[0].model: unknown gradient 'CORRECTED_GRADENT', "
                              "did you mean 'CORRECTED_GRADIENT'?"))
      << r.err;
  EXPECT_FALSE(contains(r.err, "internal error")) << r.err;
}

TEST(SphRun, ModelOfTheWrongKind) {
  const fs::path dir = copyCase(dataCase("base"), "wrongKind");
  writeText(dir / "system" / "schemes.yaml", "gradient: FULL_INVERSE2\n");
  const Result r = runCase(dir, "--validate");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_TRUE(contains(r.err, "/system/schemes.yaml:1:11: schemes.gradient: 'FULL_INVERSE2' is a laplacian model, not a gradient"))
      << r.err;
}

TEST(SphRun, MissingPluginNamesThePathLookedFor) {
  const Result r = runCase(dataCase("missingPlugin"));
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_TRUE(contains(r.err, "/system/controlDict.yaml:6:8: controlDict.libs[0]: plugin 'NoSuchPlugin' not found")) << r.err;
  const std::string looked = (kBin / "lib" / "sph" / "plugins" / "sphplugin_NoSuchPlugin.so").lexically_normal().string();
  EXPECT_TRUE(contains(r.err, "looked for " + looked)) << r.err;
  EXPECT_TRUE(contains(r.err, "available plugin ids: ")) << r.err;
  EXPECT_TRUE(contains(r.err, "FullInverse2")) << r.err;
}

TEST(SphRun, WrongAbiPluginIsRefusedOnce) {
  // The test plugin directory holds only sphplugin_WrongAbi.so (ABI 999): named in libs, it is refused with
  // its path and ABI, once, and the real plugins after it on the search path still load (no cascade of
  // "unknown model" errors).
  const std::string testPlugins = (kBin / "test-plugins").string();
  const Result r = sphRun("-case '" + dataCase("wrongAbiPlugin").string() + "' --validate", testPlugins);
  EXPECT_EQ(r.exitCode, 1);
  const std::string so = (kBin / "test-plugins" / "sphplugin_WrongAbi.so").string();
  EXPECT_TRUE(contains(r.err, "/system/controlDict.yaml:6:8: controlDict.libs[0]: plugin '" + so +
                              "' has plugin ABI 999, this libsph expects " + std::to_string(sph::kPluginAbiVersion) +
                              " (rebuild it against libsph "))
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

// Every malformed case of the corpus (tests/data/cases, all but the valid ones) is refused by sphRun with exit
// code 1 and only `<case>/...: ` lines (one line per error), never an internal error or a crash.
TEST(SphRun, EveryMalformedCorpusCaseExitsOneWithLocatedLines) {
  const std::set<std::string> valid{"base", "csvImport", "isphSettings", "freeSurfaceTank3D"};
  const std::string testPlugins = (kBin / "test-plugins").string();
  int malformed = 0;
  for (const auto& entry : fs::directory_iterator(kSource / "tests" / "data" / "cases")) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_directory() || valid.count(name)) continue;
    ++malformed;
    const Result r = sphRun("-case '" + entry.path().string() + "' --validate", name == "wrongAbiPlugin" ? testPlugins : "");
    EXPECT_EQ(r.exitCode, 1) << name << "\n" << r.err;
    EXPECT_FALSE(r.err.empty()) << name;
    std::istringstream lines(r.err);
    // (a missing file is located at the case directory itself)
    for (std::string line; std::getline(lines, line);)
      EXPECT_TRUE(line.rfind(entry.path().string() + "/", 0) == 0 ||
                  (name == "missingFile" && line.rfind(entry.path().string() + ": ", 0) == 0))
          << name << ": " << line;
    EXPECT_FALSE(contains(r.err, "internal error")) << name << "\n" << r.err;
  }
  EXPECT_GE(malformed, 30);
}

TEST(SphRun, UnknownInputAndWriteField) {
  const fs::path dir = copyCase(dataCase("base"), "unknownInput");
  writeText(dir / "system" / "schemes.yaml",
            "operators:\n"
            "  - output: g\n"
            "    model: CORRECTED_GRADIENT\n"
            "    kind: gradient\n"
            "    input: ff\n");
  writeText(dir / "system" / "controlDict.yaml", "dimension: 2\nwriteFields: [f, gg]\n");
  const Result r = runCase(dir);
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_TRUE(contains(r.err, "/system/schemes.yaml:5:12: schemes.operators[0].input: unknown field 'ff' (valid: f, u)")) << r.err;
  EXPECT_TRUE(contains(r.err, "/system/controlDict.yaml:2:18: controlDict.writeFields[1]: unknown field 'gg', did you mean 'g'?"))
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "VTK"));
}

TEST(SphRun, ValidateGoodAndBadCase) {
  const fs::path dir = copyCase(dataCase("base"), "validate");
  const Result good = runCase(dir, "--validate");
  EXPECT_EQ(good.exitCode, 0) << good.out << good.err;
  EXPECT_TRUE(contains(good.out, "case OK: 100 particles")) << good.out;
  EXPECT_FALSE(fs::exists(dir / "VTK")); // nothing is run or written
  EXPECT_FALSE(fs::exists(dir / "postProcessing"));

  const Result bad = runCase(dataCase("unknownModel"), "--validate");
  EXPECT_EQ(bad.exitCode, 1);
  EXPECT_TRUE(contains(bad.err, "schemes.laplacian: unknown laplacian 'fullInvrse'")) << bad.err;
  EXPECT_FALSE(contains(bad.out, "case OK")) << bad.out;
}

TEST(SphRun, ListPlugins) {
  const Result r = sphRun("--list-plugins");
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "FULL_INVERSE2  [laplacian]")) << r.out;
  EXPECT_TRUE(contains(r.out, "CORRECTED_GRADIENT  [gradient]")) << r.out;
  EXPECT_TRUE(contains(r.out, "exact for: 1 x y z x2 y2 z2 xy yz zx r2")) << r.out;
  EXPECT_TRUE(contains(r.out, "sphplugin_FullInverse2.so")) << r.out;
}

TEST(SphRun, CommandLineErrors) {
  Result r = sphRun("--bogus");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_TRUE(contains(r.err, "sphRun: unknown option '--bogus' (see sphRun --help)")) << r.err;
  r = sphRun("");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_TRUE(contains(r.err, "no case directory given")) << r.err;
  r = sphRun("-case");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_TRUE(contains(r.err, "option -case needs a value")) << r.err;
  r = sphRun("-case '" + dataCase("base").string() + "' -threads many");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_TRUE(contains(r.err, "'many' is not a thread count")) << r.err;
  r = runCase(dataCase("doesNotExist"));
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_TRUE(contains(r.err, "doesNotExist: case directory does not exist")) << r.err;
  r = sphRun("--help");
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_TRUE(contains(r.out, "usage: sphRun -case DIR")) << r.out;
  r = sphRun("--help-case");
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_TRUE(contains(r.out, "system/solver.yaml (optional):")) << r.out;
}

// A composite model (EDGE_CUBIC) in the operators application writes <output>_rowModel, which way built each row:
// on a box lattice the outer layer is widened (2), the inside FULL_INVERSE2 (0); the field may be requested.
TEST(SphRun, CompositeModelWritesWhichWayBuiltEachRow) {
  const fs::path dir = copyCase(dataCase("base"), "rowModel");
  writeText(dir / "system" / "schemes.yaml", "operators:\n  - {output: lap, model: EDGE_CUBIC, kind: laplacian, input: f}\n");
  writeText(dir / "system" / "controlDict.yaml",
            "application: operators\ndimension: 2\nstartTime: 0\nendTime: 1.0\nwriteInterval: 0.5\nlibs: [CubicFit]\n"
            "writeFields: [lap, lap_rowModel]\n");
  const Result r = runCase(dir);
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "field lap_rowModel says which way built each row: 0 FULL_INVERSE2, 1 CUBIC, 2 CUBIC_WIDE")) << r.out;
  const auto poly = readVtp(dir / "VTK" / "rowModel_000000.vtp");
  vtkDataArray* m = poly->GetPointData()->GetArray("lap_rowModel");
  ASSERT_NE(m, nullptr);
  std::set<int> seen;
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) {
    double x[3];
    poly->GetPoint(i, x);
    const double edge = std::min({x[0], x[1], 1.0 - x[0], 1.0 - x[1]});
    const int way = int(m->GetComponent(i, 0));
    seen.insert(way);
    if (edge < 0.1) EXPECT_EQ(way, 2) << "edge particle " << i;
  }
  EXPECT_TRUE(seen.count(0) && seen.count(2));
}

// The same field from the ISPH solver (laplacianModel): -1 on walls (no row), a way of EDGE_CUBIC on fluid rows.
TEST(SphRun, IsphWithACompositePpeLaplacianWritesLaplacianModel) {
  const fs::path dir = copyCase(kSource / "cases" / "lidDrivenCavityRe100", "laplacianModel");
  std::string schemes = readText(dir / "system" / "schemes.yaml");
  const auto at = schemes.find("laplacian:");
  ASSERT_NE(at, std::string::npos);
  schemes.replace(at, schemes.find('\n', at) - at, "laplacian: EDGE_CUBIC");
  writeText(dir / "system" / "schemes.yaml", schemes);
  std::string control = readText(dir / "system" / "controlDict.yaml");
  control.replace(control.find("writeFields:"), std::string::npos, "writeFields: [velocity, laplacianModel]\n");
  writeText(dir / "system" / "controlDict.yaml", control);
  const Result r = runCase(dir, "-endTime 0.02 -threads 1 --no-progress");
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "field laplacianModel (which way built a particle's PPE Laplacian row): -1 none (wall), 0 "
                              "FULL_INVERSE2, 1 CUBIC, 2 CUBIC_WIDE")) << r.out;
  const auto poly = readVtp(dir / "VTK" / "laplacianModel_000001.vtp");
  vtkDataArray* m = poly->GetPointData()->GetArray("laplacianModel");
  ASSERT_NE(m, nullptr);
  std::set<int> seen;
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) seen.insert(int(m->GetComponent(i, 0)));
  EXPECT_TRUE(seen.count(-1)) << "walls";
  for (int w : seen) EXPECT_TRUE(w >= -1 && w <= 2) << w;
  EXPECT_GE(seen.size(), 2u);
}

// The ISPH Laplacian's parameters come from schemes.laplacianParameters; a name the model does not declare is a
// located error before the run.
TEST(SphRun, LaplacianParametersAreCheckedAgainstTheModel) {
  const fs::path dir = copyCase(kSource / "cases" / "lidDrivenCavityRe100", "laplacianParameters");
  std::string schemes = readText(dir / "system" / "schemes.yaml");
  const auto at = schemes.find("laplacian:");
  schemes.replace(at, schemes.find('\n', at) - at, "laplacian: EDGE_CUBIC\nlaplacianParameters: {asymetryThreshold: 0.1}");
  writeText(dir / "system" / "schemes.yaml", schemes);
  const Result bad = runCase(dir, "--validate");
  EXPECT_EQ(bad.exitCode, 1);
  EXPECT_TRUE(contains(bad.err, "schemes.yaml:")) << bad.err;
  EXPECT_TRUE(contains(bad.err, "asymetryThreshold")) << bad.err;
  EXPECT_TRUE(contains(bad.err, "asymmetryThreshold")) << bad.err; // the valid names
  const auto typo = schemes.find("asymetry");
  schemes.replace(typo, 8, "asymmetry");
  writeText(dir / "system" / "schemes.yaml", schemes);
  const Result good = runCase(dir, "--validate");
  EXPECT_EQ(good.exitCode, 0) << good.err;
}

// Free-surface detection (sph/solver/modules/FreeSurface.cpp) on the still tank of cases/hydrostaticTank with spray
// above it: one lone particle and a 2 x 2 droplet. After one step exactly the top row of the water is on the
// surface (2), the two rows below it near the surface (1), the rest interior (0); both drops are isolated (3), and
// the health guard does not stop the run for their few neighbours; walls above the water are dry (-1).
TEST(SphRun, FreeSurfaceFlagsTheTopRowAndTheSpray) {
  const fs::path dir = copyCase(kSource / "cases" / "hydrostaticTank", "freeSurfaceFlags");
  std::string geometry = readText(dir / "constant" / "geometry.yaml");
  const std::string water = "  - {name: water,";
  ASSERT_NE(geometry.find(water), std::string::npos);
  geometry.replace(geometry.find(water), 0,
                   "  - {name: lone, type: box, min: [0.5, 1.125], max: [0.525, 1.15], marker: fluid}\n"
                   "  - {name: droplet, type: box, min: [0.2, 1.1], max: [0.25, 1.15], marker: fluid}\n");
  writeText(dir / "constant" / "geometry.yaml", geometry);
  const Result r = runCase(dir, "-endTime 0.0065 -threads 1 --no-progress");
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  const auto poly = readVtp(dir / "VTK" / "freeSurfaceFlags_000001.vtp");
  vtkDataArray* layer = poly->GetPointData()->GetArray("freeSurface");
  vtkDataArray* marker = poly->GetPointData()->GetArray("marker");
  ASSERT_NE(layer, nullptr);
  const double dx = 0.025;
  std::map<int, int> count; // expected layer -> particles checked
  int dryWalls = 0;
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) {
    double x[3];
    poly->GetPoint(i, x);
    const int got = int(layer->GetComponent(i, 0));
    if (marker->GetComponent(i, 0) != 0) { // a wall: dry above the water (no fluid within 1.5 dx of its boundary point)
      dryWalls += got == -1;
      EXPECT_EQ(got == -1, x[1] > 1.0 + dx) << "wall at " << x[0] << ", " << x[1];
      continue;
    }
    const int want = x[1] > 1.05 ? 3 : x[1] > 1 - dx ? 2 : x[1] > 1 - 3 * dx ? 1 : 0;
    EXPECT_EQ(got, want) << "fluid at " << x[0] << ", " << x[1];
    ++count[want];
  }
  EXPECT_EQ(count[3], 5);  // the lone particle and the droplet
  EXPECT_EQ(count[2], 40); // the top row
  EXPECT_EQ(count[1], 80);
  EXPECT_GT(dryWalls, 0);
}

// Probes that cannot be honoured are refused before the run, each with its file and line: a field the case does
// not produce, a front without a direction.
TEST(SphRun, BadProbesAreRefusedWithTheirLine) {
  const fs::path dir = copyCase(kSource / "cases" / "hydrostaticTank", "badProbes");
  std::string sample = readText(dir / "system" / "sample.yaml");
  sample.replace(sample.find("field: pressure}"), 16, "field: nonsense}");
  sample.replace(sample.find("direction: [0, 1]"), 17, "direction: [0, 0]");
  writeText(dir / "system" / "sample.yaml", sample);
  const Result r = runCase(dir, "-endTime 0.01 -threads 1 --no-progress");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_TRUE(contains(r.err, "sample.yaml:12:") && contains(r.err, "sample.probes.fronts[0].direction: the direction must not be zero")) << r.err;
  const Result r2 = [&] {
    std::string fixed = readText(dir / "system" / "sample.yaml");
    fixed.replace(fixed.find("direction: [0, 0]"), 17, "direction: [0, 1]");
    writeText(dir / "system" / "sample.yaml", fixed);
    return runCase(dir, "-endTime 0.01 -threads 1 --no-progress");
  }();
  EXPECT_EQ(r2.exitCode, 1);
  EXPECT_TRUE(contains(r2.err, "sample.yaml:10:") && contains(r2.err, "probe 'p_floor': field 'nonsense' is not produced by this case")) << r2.err;
}

// The free surface in 3D: a still tank of 12^3 particles (tests/data/cases/freeSurfaceTank3D) to t sqrt(g/H) = 1.
// The top layer (144) is on the surface, the two below (288) near it; the pressure stays hydrostatic (measured max
// deviation 6.5e-4 rho g H at dx = H/12).
TEST(SphRun, FreeSurfaceTank3DIsHydrostatic) {
  const fs::path dir = copyCase(dataCase("freeSurfaceTank3D"), "freeSurfaceTank3D");
  const Result r = runCase(dir, "-threads 1 --no-progress");
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  const auto poly = readVtp(dir / "VTK" / "freeSurfaceTank3D_000001.vtp");
  vtkDataArray* layer = poly->GetPointData()->GetArray("freeSurface");
  vtkDataArray* marker = poly->GetPointData()->GetArray("marker");
  ASSERT_NE(layer, nullptr);
  std::map<int, int> count;
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i)
    if (marker->GetComponent(i, 0) == 0) ++count[int(layer->GetComponent(i, 0))];
  EXPECT_EQ(count[2], 144);
  EXPECT_EQ(count[1], 288);
  EXPECT_EQ(count[0], 1296);
  const std::string deviation = readText(dir / "postProcessing" / "deviation.md");
  const auto at = deviation.find("| hydrostatic_pressure (all fluid particles) |");
  ASSERT_NE(at, std::string::npos) << deviation;
  std::stringstream row(deviation.substr(at));
  std::string cell;
  std::vector<std::string> cells;
  while (std::getline(row, cell, '|') && cells.size() < 5) cells.push_back(cell);
  EXPECT_LT(std::stod(cells[4]), 2e-3) << deviation; // max / (rho g H)
}
