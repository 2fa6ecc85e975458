// Case loader: a valid case loads with defaults resolved; every kind of user error is reported with the
// exact `file:line:col: key.path:` prefix; several errors in one case are all reported; field expressions.
// The malformed cases live in tests/data/cases/<name>/ (each a copy of base/ with one change).
#include "sph/case/Case.hpp"
#include "sph/case/Geometry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <sstream>

using namespace sph;
namespace fs = std::filesystem;

namespace {

std::string caseDir(const std::string& name) { return std::string(SPH_SOURCE_DIR) + "/tests/data/cases/" + name; }

std::vector<UserError> loadErrors(const std::string& name) {
  try {
    loadCase(caseDir(name));
  } catch (const UserErrors& e) {
    return e.errors();
  }
  ADD_FAILURE() << "case '" << name << "' loaded without errors";
  return {};
}

// The error's rendered text starts with `<case>/<file>:<line>:<col>: <key>: ` and its message contains `text`.
void expectError(const UserError& e, const std::string& name, const std::string& file, int line, int col,
                 const std::string& key, const std::string& text) {
  const std::string prefix = caseDir(name) + "/" + file + ":" + std::to_string(line) + ":" + std::to_string(col) +
                             ": " + key + ": ";
  EXPECT_EQ(std::string(e.what()).substr(0, prefix.size()), prefix) << e.what();
  EXPECT_NE(e.message().find(text), std::string::npos) << e.what();
  EXPECT_EQ(e.where().key, key);
}

// Exactly one error, as above.
UserError expectOnlyError(const std::string& name, const std::string& file, int line, int col, const std::string& key,
                          const std::string& text) {
  const auto errors = loadErrors(name);
  EXPECT_EQ(errors.size(), 1u);
  if (errors.size() != 1)
    for (const auto& e : errors) std::cerr << "  reported: " << e.what() << "\n";
  if (errors.empty()) return UserError("none");
  expectError(errors[0], name, file, line, col, key, text);
  return errors[0];
}

std::string readText(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

} // namespace

TEST(CaseTest, ValidCaseLoads) {
  const Case c = loadCase(caseDir("base"));
  EXPECT_EQ(c.dimension(), 2);
  EXPECT_EQ(c.control.application, Application::Operators);
  EXPECT_DOUBLE_EQ(c.control.endTime, 1.0);
  ASSERT_TRUE(c.control.writeInterval.has_value());
  EXPECT_DOUBLE_EQ(*c.control.writeInterval, 0.5);
  EXPECT_FALSE(c.control.deltaT.has_value());
  EXPECT_DOUBLE_EQ(c.control.cfl, 0.2);
  EXPECT_TRUE(c.control.progress);
  ASSERT_EQ(c.control.libs.size(), 1u);
  EXPECT_EQ(c.control.libs[0].value, "FullInverse2");
  EXPECT_EQ(c.control.libs[0].where.line, 6);
  EXPECT_EQ(c.control.libs[0].where.column, 8);
  EXPECT_EQ(c.control.libs[0].where.key, "controlDict.libs[0]");

  EXPECT_EQ(c.schemes.kernel, KernelType::WendlandC2);
  EXPECT_DOUBLE_EQ(c.schemes.hOverDx, 1.3);
  EXPECT_EQ(c.schemes.neighbourSearch, NeighbourBackend::CellList);
  // Model names keep their source location for the app's "unknown laplacian" message.
  EXPECT_EQ(c.schemes.laplacian.value, "FULL_INVERSE2");
  EXPECT_EQ(c.schemes.laplacian.where.file, caseDir("base") + "/system/schemes.yaml");
  EXPECT_EQ(c.schemes.laplacian.where.line, 2);
  EXPECT_EQ(c.schemes.laplacian.where.column, 12);
  EXPECT_EQ(c.schemes.laplacian.where.key, "schemes.laplacian");
  EXPECT_EQ(c.schemes.gradient.value, "CORRECTED_GRADIENT"); // default, located at the mapping
  EXPECT_EQ(c.schemes.gradient.where.key, "schemes.gradient");
  ASSERT_EQ(c.schemes.operators.size(), 1u);
  const OperatorTask& op = c.schemes.operators[0];
  EXPECT_EQ(op.output.value, "lapF");
  EXPECT_EQ(op.model.value, "FULL_INVERSE2");
  EXPECT_EQ(op.model.where.line, 5);
  EXPECT_EQ(op.model.where.key, "schemes.operators[0].model");
  EXPECT_EQ(op.kind, OperatorKind::Laplacian);
  EXPECT_EQ(op.input.value, "f");

  EXPECT_DOUBLE_EQ(c.geometry.spacing, 0.1);
  EXPECT_EQ(c.geometry.periodic, (std::vector<bool>{false, false}));
  ASSERT_EQ(c.geometry.regions.size(), 1u);
  EXPECT_EQ(c.geometry.regions[0].name, "water");
  EXPECT_EQ(c.geometry.regions[0].markerId, 0);
  const auto markers = markerTable(c);
  ASSERT_EQ(markers.size(), 2u);
  EXPECT_EQ(markers.at("fluid").id, 0);
  EXPECT_EQ(markers.at("fluid").type, "fluid");
  EXPECT_EQ(markers.at("wall").id, 1);
  EXPECT_EQ(markers.at("wall").type, "wall");

  EXPECT_DOUBLE_EQ(c.physics.density, 1.0);
  EXPECT_EQ(c.physics.bodyForce, (std::vector<double>{0.0, 0.0}));
  ASSERT_EQ(c.physics.fields.size(), 2u);
  EXPECT_FALSE(c.physics.fields[0].isVector);
  EXPECT_TRUE(c.physics.fields[1].isVector);
}

TEST(CaseTest, ResolvedConfigContainsDefaults) {
  // Work on a copy: writeResolvedConfig writes into the case directory.
  const fs::path tmp = fs::path(SPH_BINARY_DIR) / "caseTestResolved";
  fs::remove_all(tmp);
  fs::copy(caseDir("base"), tmp, fs::copy_options::recursive);
  const Case c = loadCase(tmp.string());
  for (const char* expected : {"kernel: wendlandC2", "cfl: 0.2", "neighbourSearch: cellList", "gradient: CORRECTED_GRADIENT",
                               "periodic: [false, false]", "bodyForce: [0, 0]", "viscosity: 0", "threads: 0"})
    EXPECT_NE(c.resolvedConfig.find(expected), std::string::npos) << expected << "\n" << c.resolvedConfig;
  // User values are kept as written; the auto-assigned marker ids are shown.
  EXPECT_NE(c.resolvedConfig.find("hOverDx: 1.3"), std::string::npos);
  EXPECT_NE(c.resolvedConfig.find("id: 1"), std::string::npos);
  const std::string path = writeResolvedConfig(c);
  EXPECT_EQ(fs::path(path), tmp / "postProcessing" / "resolvedConfig.yaml");
  EXPECT_EQ(readText(path), c.resolvedConfig);
  fs::remove_all(tmp);
}

TEST(CaseTest, YamlSyntaxError) {
  const auto errors = loadErrors("syntaxError");
  ASSERT_EQ(errors.size(), 1u);
  const std::string prefix = caseDir("syntaxError") + "/system/controlDict.yaml:3:13: ";
  EXPECT_EQ(std::string(errors[0].what()).substr(0, prefix.size()), prefix) << errors[0].what();
  EXPECT_NE(errors[0].message().find("YAML syntax error"), std::string::npos);
}

TEST(CaseTest, UnknownKey) {
  const UserError e = expectOnlyError("unknownKey", "system/controlDict.yaml", 4, 1, "controlDict.endTme", "unknown key 'endTme'");
  EXPECT_NE(e.message().find("did you mean 'endTime'"), std::string::npos);
  EXPECT_EQ(e.hint().rfind("valid: application, dimension, startTime, endTime, deltaT", 0), 0u) << e.hint();
}

TEST(CaseTest, WrongType) {
  expectOnlyError("wrongType", "system/controlDict.yaml", 5, 16, "controlDict.writeInterval", "expected a number, got 'abc'");
}

TEST(CaseTest, MissingRequiredKey) {
  // Located at the parent mapping (the document).
  expectOnlyError("missingRequired", "system/controlDict.yaml", 1, 1, "controlDict.dimension",
                  "missing required key 'dimension'");
}

TEST(CaseTest, OutOfRangeNegativeSpacing) {
  expectOnlyError("negativeSpacing", "constant/geometry.yaml", 1, 10, "geometry.spacing", "must be > 0");
}

TEST(CaseTest, OutOfRangeHOverDx) {
  expectOnlyError("hOverDxZero", "system/schemes.yaml", 1, 10, "schemes.hOverDx", "must be > 0");
}

TEST(CaseTest, OutOfRangeCfl) {
  expectOnlyError("cflTooLarge", "system/controlDict.yaml", 6, 6, "controlDict.cfl", "must be <= 1");
}

TEST(CaseTest, EndTimeBeforeStartTime) {
  expectOnlyError("endBeforeStart", "system/controlDict.yaml", 4, 10, "controlDict.endTime",
                  "endTime must not be before startTime");
}

TEST(CaseTest, UnknownEnumValue) {
  const UserError e = expectOnlyError("unknownEnum", "system/schemes.yaml", 2, 18, "schemes.neighbourSearch",
                                      "unknown value 'kdTre'");
  EXPECT_EQ(e.hint(), "valid: cellList, kdTree");
}

TEST(CaseTest, MissingFile) {
  const auto errors = loadErrors("missingFile");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(std::string(errors[0].what()), caseDir("missingFile") + ": missing file system/schemes.yaml");
}

TEST(CaseTest, MissingCaseDirectory) {
  try {
    loadCase(caseDir("doesNotExist"));
    FAIL() << "expected an error";
  } catch (const UserErrors& e) {
    ASSERT_EQ(e.errors().size(), 1u);
    EXPECT_EQ(std::string(e.what()), caseDir("doesNotExist") + ": case directory does not exist");
  }
}

TEST(CaseTest, UndefinedMarker) {
  const UserError e = expectOnlyError("undefinedMarker", "constant/geometry.yaml", 10, 13, "geometry.regions[0].marker",
                                      "marker 'lidd' is not defined");
  EXPECT_EQ(e.hint(), "valid: fluid, wall");
}

TEST(CaseTest, EmptyGeometry) {
  expectOnlyError("emptyGeometry", "constant/geometry.yaml", 5, 10, "geometry.regions", "empty geometry");
}

TEST(CaseTest, BoxNotMultipleOfSpacing) {
  expectOnlyError("notMultiple", "constant/geometry.yaml", 9, 10, "geometry.regions[0].max",
                  "box length 1.05 is not a multiple of spacing 0.1");
}

TEST(CaseTest, BadCsvHeader) {
  const auto errors = loadErrors("badCsvHeader");
  ASSERT_EQ(errors.size(), 2u); // 'q' is unknown, so 'y' is missing
  expectError(errors[0], "badCsvHeader", "particles.csv", 1, 3, "geometry.regions[0].file", "unknown column 'q'");
  expectError(errors[1], "badCsvHeader", "particles.csv", 1, 1, "geometry.regions[0].file", "missing column 'y'");
}

TEST(CaseTest, NanCoordinateInCsv) {
  expectOnlyError("nanCsv", "particles.csv", 3, 6, "geometry.regions[0].file", "non-finite value 'nan' in column 'y'");
}

TEST(CaseTest, CsvDimensionMismatch) {
  expectOnlyError("dimensionMismatch", "particles.csv", 1, 5, "geometry.regions[0].file", "dimension mismatch");
}

TEST(CaseTest, BadExpression) {
  expectOnlyError("badExpression", "constant/physics.yaml", 4, 17, "physics.fields.f.expression",
                  "cannot parse expression: ");
}

TEST(CaseTest, AllErrorsInOneCaseAreReported) {
  const auto errors = loadErrors("multipleErrors");
  ASSERT_EQ(errors.size(), 5u);
  const std::string n = "multipleErrors";
  expectError(errors[0], n, "system/controlDict.yaml", 4, 1, "controlDict.endTme", "unknown key 'endTme'");
  expectError(errors[1], n, "system/schemes.yaml", 1, 10, "schemes.hOverDx", "must be > 0");
  expectError(errors[2], n, "system/schemes.yaml", 2, 9, "schemes.kernel", "unknown value 'gaussian'");
  expectError(errors[3], n, "constant/geometry.yaml", 10, 13, "geometry.regions[0].marker", "marker 'lidd' is not defined");
  expectError(errors[4], n, "constant/physics.yaml", 6, 17, "physics.fields.u.expression", "needs 2 expressions, got 3");
  // The combined message has one line per error.
  try {
    loadCase(caseDir(n));
  } catch (const UserErrors& e) {
    const std::string all = e.what();
    EXPECT_EQ(std::count(all.begin(), all.end(), '\n'), 4);
  }
}

TEST(CaseTest, EvaluateFields) {
  const Case c = loadCase(caseDir("base"));
  ParticleCloud<2> cloud = buildParticles<2>(c);
  evaluateFields<2>(c, cloud, 0.0);
  ASSERT_TRUE(cloud.hasScalar("f"));
  ASSERT_TRUE(cloud.hasVector("u"));
  for (Index i = 0; i < cloud.size(); ++i) {
    const Vec<2> x = cloud.x(i);
    EXPECT_NEAR(cloud.scalar("f")[i], std::sin(std::numbers::pi * x[0]) * std::cos(std::numbers::pi * x[1]), 1e-14);
    EXPECT_DOUBLE_EQ(cloud.vector("u")(i, 0), x[1]);
    EXPECT_DOUBLE_EQ(cloud.vector("u")(i, 1), -x[0]);
  }
  // t and z are variables too (z = 0 in 2D).
  const Eigen::VectorXd v = evaluateExpression<2>("2*t + z + 1", cloud, 1.5);
  EXPECT_DOUBLE_EQ(v.minCoeff(), 4.0);
  EXPECT_DOUBLE_EQ(v.maxCoeff(), 4.0);
}

TEST(CaseTest, ExpressionErrors) {
  EXPECT_TRUE(expressionError("x^2 + sin(y)*t").empty());
  EXPECT_FALSE(expressionError("sin(").empty());
  EXPECT_FALSE(expressionError("q + 1").empty()); // unknown variable
  ParticleCloud<2> cloud(3);
  const ErrorLocation where{"physics.yaml", 4, 17, "physics.fields.f.expression"};
  try {
    evaluateExpression<2>("x*", cloud, 0.0, where);
    FAIL() << "expected an error";
  } catch (const UserError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("physics.yaml:4:17: physics.fields.f.expression: cannot parse expression: ", 0), 0u)
        << e.what();
  }
}

TEST(CaseTest, DescribeCaseFiles) {
  const std::string ref = describeCaseFiles();
  EXPECT_NE(ref.find("system/controlDict.yaml:\n"), std::string::npos);
  EXPECT_NE(ref.find("  cfl: a number > 0 and <= 1, default 0.2 -- "), std::string::npos) << ref;
  EXPECT_NE(ref.find("  dimension: an integer >= 2 and <= 3, required"), std::string::npos) << ref;
  EXPECT_NE(ref.find("    epsilon: a number >= 0 and <= 0.5, required"), std::string::npos) << ref; // nested
  EXPECT_NE(ref.find("kernel: one of: cubicSpline, quinticSpline, wendlandC2, wendlandC4, default wendlandC2"),
            std::string::npos);
}

// ---- system/solver.yaml and system/sample.yaml (optional files) --------------------------------------------

TEST(CaseTest, SolverAndSampleDefaults) {
  const Case c = loadCase(caseDir("base")); // has neither file
  EXPECT_DOUBLE_EQ(c.solver.number("ppe.tolerance"), 1e-8);
  EXPECT_EQ(c.solver.integer("ppe.maxIterations"), 2000);
  EXPECT_TRUE(c.solver.flag("shifting.enabled"));
  EXPECT_DOUBLE_EQ(c.solver.number("shifting.A"), 2.0);
  EXPECT_DOUBLE_EQ(c.solver.number("shifting.R"), 0.2);
  EXPECT_DOUBLE_EQ(c.solver.number("shifting.n"), 4.0);
  EXPECT_DOUBLE_EQ(c.solver.number("shifting.maxShift"), 0.1);
  EXPECT_DOUBLE_EQ(c.solver.number("viscousNumber"), 0.125);
  EXPECT_DOUBLE_EQ(c.solver.number("referenceVelocity"), 0.0);
  EXPECT_DOUBLE_EQ(c.solver.number("steadyStateTolerance"), 0.0);
  EXPECT_DOUBLE_EQ(c.solver.number("maxSpeedFactor"), 100.0);
  EXPECT_TRUE(c.sample.lines.empty());
  EXPECT_EQ(c.schemes.viscousLaplacian.value, ""); // same as laplacian
  EXPECT_EQ(c.schemes.viscousLaplacian.where.key, "schemes.viscousLaplacian");
  // Both files appear in the resolved configuration with their defaults.
  for (const char* expected : {"solver:", "maxIterations: 2000", "tolerance: 1e-08", "viscousNumber: 0.125",
                               "maxSpeedFactor: 100", "enabled: true", "sample:", "lines: []"})
    EXPECT_NE(c.resolvedConfig.find(expected), std::string::npos) << expected << "\n" << c.resolvedConfig;
}

TEST(CaseTest, SolverAndSampleSettings) {
  const std::string dir = caseDir("isphSettings");
  const Case c = loadCase(dir);
  EXPECT_DOUBLE_EQ(c.solver.number("ppe.tolerance"), 1e-10);
  EXPECT_EQ(c.solver.integer("ppe.maxIterations"), 2000);
  EXPECT_FALSE(c.solver.flag("shifting.enabled"));
  EXPECT_DOUBLE_EQ(c.solver.number("shifting.A"), 1.5);
  EXPECT_DOUBLE_EQ(c.solver.number("shifting.maxShift"), 0.1);
  EXPECT_DOUBLE_EQ(c.solver.number("viscousNumber"), 0.25);
  EXPECT_DOUBLE_EQ(c.solver.number("referenceVelocity"), 1.0);
  EXPECT_DOUBLE_EQ(c.solver.number("maxSpeedFactor"), 20.0);
  EXPECT_EQ(c.schemes.viscousLaplacian.value, "NORMAL");
  EXPECT_EQ(c.schemes.viscousLaplacian.where.line, 8);
  EXPECT_EQ(c.schemes.viscousLaplacian.where.column, 19);
  ASSERT_EQ(c.sample.lines.size(), 2u);
  const SampleLine& a = c.sample.lines[0];
  EXPECT_EQ(a.name, "centreU");
  EXPECT_EQ(a.start, (std::vector<double>{0.5, 0.0}));
  EXPECT_EQ(a.end, (std::vector<double>{0.5, 1.0}));
  EXPECT_EQ(a.points, 51);
  EXPECT_EQ(a.field, "velocity");
  EXPECT_EQ(a.component, 0);
  EXPECT_EQ(fs::path(a.referenceFile), fs::path(dir) / "reference/ghia_u.csv");
  EXPECT_EQ(a.referenceAxis, 1);
  EXPECT_DOUBLE_EQ(a.coordinateScale, 1.0);
  EXPECT_DOUBLE_EQ(a.valueScale, 2.0);
  EXPECT_EQ(a.where.line, 2);
  EXPECT_EQ(a.where.key, "sample.lines[0]");
  EXPECT_EQ(a.whereField.key, "sample.lines[0].field"); // default value: located at the entry
  EXPECT_EQ(a.whereField.line, 2);
  const SampleLine& b = c.sample.lines[1];
  EXPECT_EQ(b.points, 101);
  EXPECT_EQ(b.component, 1);
  EXPECT_TRUE(b.referenceFile.empty());
  for (const char* expected : {"viscousLaplacian: NORMAL", "tolerance: 1e-10", "R: 0.2", "name: centreV", "points: 101"})
    EXPECT_NE(c.resolvedConfig.find(expected), std::string::npos) << expected << "\n" << c.resolvedConfig;
}

TEST(CaseTest, SolverUnknownKey) {
  const UserError e = expectOnlyError("solverUnknownKey", "system/solver.yaml", 3, 1, "solver.viscosNumber",
                                      "unknown key 'viscosNumber'");
  EXPECT_NE(e.message().find("did you mean 'viscousNumber'"), std::string::npos) << e.what();
  EXPECT_NE(e.hint().find("valid: viscousNumber, reorderParticles, referenceVelocity, energyBudget, neighbourSkin, freeSurface, densityRelaxation, surfaceCollision, positiveLaplacian, wallInterpolation, wallInterpolationLimit, timeScheme, ppe"), std::string::npos) << e.hint();
}

TEST(CaseTest, SolverShiftingOutOfRange) {
  expectOnlyError("shiftingBadA", "system/solver.yaml", 3, 6, "solver.shifting.A", "must be > 0, got 0");
}

TEST(CaseTest, SampleMissingReferenceFile) {
  const UserError e = expectOnlyError("sampleMissingReference", "system/sample.yaml", 6, 13,
                                      "sample.lines[0].reference.file", "missing file reference/missing.csv");
  EXPECT_EQ(e.hint(), "path is relative to the case directory");
}

TEST(CaseTest, SampleWrongPointLength) {
  expectOnlyError("sampleBadPoint", "system/sample.yaml", 3, 12, "sample.lines[0].start", "expected 2 entries, got 3");
}

TEST(CaseTest, SampleReferenceAxisAndScale) {
  const auto errors = loadErrors("sampleZeroScale");
  ASSERT_EQ(errors.size(), 2u);
  expectError(errors[0], "sampleZeroScale", "system/sample.yaml", 7, 13, "sample.lines[0].reference.axis", "must be <= 1, got 2");
  expectError(errors[1], "sampleZeroScale", "system/sample.yaml", 8, 19, "sample.lines[0].reference.valueScale",
              "must not be 0");
}

TEST(CaseTest, DescribeSolverAndSampleFiles) {
  const std::string ref = describeCaseFiles();
  EXPECT_NE(ref.find("system/solver.yaml (optional):\n"), std::string::npos) << ref;
  EXPECT_NE(ref.find("system/sample.yaml (optional):\n"), std::string::npos) << ref;
  EXPECT_NE(ref.find("    A: a number > 0, default 2 -- "), std::string::npos) << ref;
  EXPECT_NE(ref.find("  viscousNumber: a number > 0 and <= 0.5, default 0.125"), std::string::npos) << ref;
  EXPECT_NE(ref.find("    points: an integer >= 2, default 101"), std::string::npos) << ref;
  EXPECT_NE(ref.find("      file: a string, required"), std::string::npos) << ref;
  EXPECT_NE(ref.find("  viscousLaplacian: a string, optional"), std::string::npos) << ref;
}

// ---- particle files and geometry (the malformed-case corpus, continued) -------------------------------------

TEST(CaseTest, InfCoordinateInCsv) {
  expectOnlyError("infCsv", "particles.csv", 3, 1, "geometry.regions[0].file", "non-finite value 'inf' in column 'x'");
}

TEST(CaseTest, DuplicateParticleInCsv) {
  expectOnlyError("duplicateCsv", "particles.csv", 4, 1, "geometry.regions[0].file",
                  "particle (0.25, 0.25) coincides with the particle on line 2: distance 0 < 1e-06 dx");
}

TEST(CaseTest, FileParticleCoincidesWithBoxParticle) {
  expectOnlyError("fileOverBox", "probes.csv", 2, 1, "geometry.regions[1].file",
                  "particle (0.55, 0.45) coincides with a particle of region 'water'");
}

TEST(CaseTest, CsvParticleOutsideDomain) {
  expectOnlyError("csvOutsideDomain", "particles.csv", 3, 1, "geometry.regions[0].file",
                  "particle outside the domain: x = 1.5 not in [0, 1]");
}

TEST(CaseTest, CsvWrongFieldCount) {
  expectOnlyError("csvFieldCount", "particles.csv", 3, 1, "geometry.regions[0].file", "expected 2 fields, got 3");
}

TEST(CaseTest, CsvUndefinedMarker) {
  const UserError e = expectOnlyError("csvUndefinedMarker", "particles.csv", 3, 11, "geometry.regions[0].file",
                                      "marker 'lidd' is not defined");
  EXPECT_EQ(e.hint(), "valid: fluid, wall");
}

TEST(CaseTest, EmptyCsvFile) {
  expectOnlyError("emptyCsv", "particles.csv", 1, 1, "geometry.regions[0].file", "empty file, expected a header line");
}

TEST(CaseTest, MissingParticleFile) {
  const UserError e = expectOnlyError("missingParticleFile", "constant/geometry.yaml", 8, 11, "geometry.regions[0].file",
                                      "missing file nowhere.csv");
  EXPECT_EQ(e.hint(), "path is relative to the case directory");
}

TEST(CaseTest, CsvDimensionMismatch3d) {
  expectOnlyError("dimensionMismatch3d", "particles.csv", 1, 1, "geometry.regions[0].file",
                  "missing column 'z' (dimension mismatch: the case is 3-dimensional)");
}

// A VTP file has no line numbers: the error is `<file>: <key>: ...` with the reader's reason.
TEST(CaseTest, VtpFileThatIsNotVtk) {
  const auto errors = loadErrors("vtpNotVtk");
  ASSERT_EQ(errors.size(), 1u);
  const std::string file = caseDir("vtpNotVtk") + "/particles.vtp";
  EXPECT_EQ(std::string(errors[0].what()),
            file + ": geometry.regions[0].file: cannot read '" + file + "': not a VTK XML PolyData (.vtp) file");
}

TEST(CaseTest, TruncatedVtpFile) {
  const auto errors = loadErrors("vtpTruncated");
  ASSERT_EQ(errors.size(), 1u);
  const std::string what = errors[0].what();
  EXPECT_EQ(what.rfind(caseDir("vtpTruncated") + "/particles.vtp: geometry.regions[0].file: cannot read '", 0), 0u) << what;
  EXPECT_NE(errors[0].hint().find("Error parsing XML in stream at line 8"), std::string::npos) << what;
  EXPECT_EQ(what.find('\n'), std::string::npos) << what; // one line
}

TEST(CaseTest, VtpDimensionMismatch) {
  const auto errors = loadErrors("vtpDimensionMismatch");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].message().find("dimension mismatch: 3D points in 2D case"), std::string::npos) << errors[0].what();
  EXPECT_EQ(errors[0].hint(), "point 1 has z = 0.5");
}

TEST(CaseTest, BoxRegionOutsideDomain) {
  expectOnlyError("boxOutsideDomain", "constant/geometry.yaml", 9, 10, "geometry.regions[0].max",
                  "region 'water' extends outside the domain: max[0] = 1.2 > domain.max[0] = 1");
}

TEST(CaseTest, InvertedDomain) {
  expectOnlyError("domainInverted", "constant/geometry.yaml", 4, 8, "geometry.domain.max",
                  "domain.max[1] must be > domain.min[1], got 0 <= 1");
}

TEST(CaseTest, OutOfRangeDeltaT) {
  expectOnlyError("negativeDeltaT", "system/controlDict.yaml", 7, 9, "controlDict.deltaT", "must be > 0, got -0.01");
}

TEST(CaseTest, OutOfRangeDisorder) {
  expectOnlyError("disorderTooLarge", "constant/geometry.yaml", 12, 16, "geometry.regions[0].disorder.epsilon",
                  "must be <= 0.5, got 0.8");
}

TEST(CaseTest, TooManyParticlesIsRefusedBeforeAllocating) {
  const UserError e = expectOnlyError("tooManyParticles", "constant/geometry.yaml", 6, 5, "geometry.regions[0]",
                                      "region 'water' would make the geometry 1e+14 particles at spacing 1e-07, more than "
                                      "the limit of 100000000");
  EXPECT_EQ(e.hint(), "check geometry.spacing and the box size");
}

TEST(CaseTest, DocumentThatIsNotAMapping) {
  expectOnlyError("notAMapping", "system/controlDict.yaml", 1, 1, "controlDict", "expected a mapping, got 'operators'");
}

TEST(CaseTest, ParticleLimitIsAdjustable) {
  const Index saved = particleLimit();
  setParticleLimit(99); // base makes 100
  const UserError e = expectOnlyError("base", "constant/geometry.yaml", 6, 5, "geometry.regions[0]",
                                      "would make the geometry 100 particles at spacing 0.1, more than the limit of 99");
  setParticleLimit(saved);
  EXPECT_EQ(buildParticles<2>(loadCase(caseDir("base"))).size(), 100);
}

// ---- boundary conditions and wall shapes ------------------------------------------------------------------

TEST(CaseTest, MarkerTypeWithoutAModelIsRefused) {
  const UserError e = expectOnlyError("markerTypeInlet", "constant/geometry.yaml", 15, 11, "geometry.markers.intake.type",
                                      "unknown value 'inlet'");
  EXPECT_NE(std::string(e.what()).find("valid: fluid, lid, regularisedLid, slipWall, wall"), std::string::npos) << e.what();
}

TEST(CaseTest, MarkerValuesTheModelCannotHonourAreRefused) {
  expectOnlyError("regularisedLidWithoutExtent", "constant/geometry.yaml", 14, 3, "geometry.markers.top",
                  "regularisedLid needs extent: [x0, x1] with x1 > x0");
}

TEST(CaseTest, MarkerParameterTheModelDoesNotDeclareIsRefused) {
  expectOnlyError("markerParameterOfOtherModel", "constant/geometry.yaml", 14, 22, "geometry.markers.wall.angularVelocity",
                  "not a parameter of boundary condition 'slipWall'");
}

TEST(CaseTest, ShapeWithoutAnInsideIsRefused) {
  expectOnlyError("circleWithoutInside", "constant/geometry.yaml", 11, 60, "geometry.regions[1].radius",
                  "circle 'post' has no inside: radius 0");
}

TEST(CaseTest, WallLayerThinnerThanTheSupportRadiusIsRefused) {
  const UserError e = expectOnlyError("thinWallLayer", "constant/geometry.yaml", 6, 74, "geometry.regions[0].layers",
                                      "thinner than the kernel support radius 2.6 dx");
  EXPECT_NE(std::string(e.what()).find("use layers: 3 or more"), std::string::npos) << e.what();
}

TEST(CaseTest, TaylorCouetteMarkersNameTheirModelsAndParameters) {
  const Case c = loadCase(std::string(SPH_SOURCE_DIR) + "/cases/taylorCouette");
  const auto markers = markerTable(c);
  EXPECT_EQ(markers.at("inner").type, "wall");
  EXPECT_EQ(markers.at("inner").parameters.at("angularVelocity"), std::vector<double>{1.0});
  EXPECT_EQ(markers.at("inner").parameters.at("centre"), (std::vector<double>{0.0, 0.0}));
  EXPECT_TRUE(markers.at("outer").parameters.empty());
  ASSERT_EQ(c.geometry.regions.size(), 3u);
  EXPECT_EQ(c.geometry.regions[0].type, RegionType::Circle);
  EXPECT_FALSE(c.geometry.regions[0].fluidInside);
  EXPECT_TRUE(c.geometry.regions[1].fluidInside);
  EXPECT_EQ(c.geometry.regions[2].type, RegionType::Annulus);
}

TEST(CaseTest, SelfCrossingPolygonIsRefused) {
  expectOnlyError("polygonSelfCrossing", "constant/geometry.yaml", 11, 45, "geometry.regions[1].vertices",
                  "polygon 'bowtie' has no inside: edges 0 and 2 cross");
}

// Output files carry the case directory's own name, however the directory was written ("-case .", a trailing
// slash, a relative path).
TEST(CaseTest, NameIsTheDirectorysOwnName) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "sph_case_name_test" / "myCase";
  fs::create_directories(dir);
  Case c;
  for (const std::string& d : {dir.string(), dir.string() + "/", (dir / ".").string(), (dir / "sub" / "..").string()}) {
    c.dir = d;
    EXPECT_EQ(c.name(), "myCase") << d;
  }
  const fs::path cwd = fs::current_path();
  fs::current_path(dir);
  c.dir = ".";
  EXPECT_EQ(c.name(), "myCase");
  fs::current_path(cwd);
}
