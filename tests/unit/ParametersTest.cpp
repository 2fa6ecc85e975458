// Declared parameters (sph/core/Parameters.hpp, sph/formats/ParameterSchema.hpp): a setting declared once by the
// part that reads it feeds the file's schema (validation, defaults, --help-case) and the values read back.
#include "sph/core/Parameters.hpp"
#include "sph/formats/ParameterSchema.hpp"

#include <gtest/gtest.h>

#include <sstream>

using namespace sph;

namespace {
// A section of its own, so the test does not depend on (or disturb) the solver's declarations.
const char* kSection = "parametersTest";
const bool declared = [] {
  addParameterGroup(kSection, ParameterGroup("", "top", 0)
                                  .number("cfl", 0.2, "CFL number", ParameterRange().greaterThan(0).atMost(1))
                                  .flag("verbose", false, "talk"));
  addParameterGroup(kSection, ParameterGroup("ppe", "pressure solve", 10)
                                  .integer("maxIterations", 100, "limit", ParameterRange().atLeast(1))
                                  .choice("solver", "auto", {"auto", "gmres", "bicgstab"}, "Krylov method"));
  return true;
}();

yaml::Errors validate(YAML::Node doc) {
  yaml::Errors errors;
  yaml::parameterSchema(kSection).validate(doc, "solver.yaml", kSection, errors);
  return errors;
}
} // namespace

TEST(Parameters, DefaultsComeFromTheDeclaration) {
  ASSERT_TRUE(declared);
  const ParameterValues v = ParameterValues::defaults(kSection);
  EXPECT_EQ(v.number("cfl"), 0.2);
  EXPECT_FALSE(v.flag("verbose"));
  EXPECT_EQ(v.integer("ppe.maxIterations"), 100);
  EXPECT_EQ(v.choice("ppe.solver"), "auto");
}

TEST(Parameters, SetRefusesWhatWasNotDeclared) {
  ParameterValues v = ParameterValues::defaults(kSection);
  v.set("cfl", 0.5);
  EXPECT_EQ(v.number("cfl"), 0.5);
  v.set("cfl", 1LL); // an integer where a number is declared
  EXPECT_EQ(v.number("cfl"), 1.0);
  try {
    v.set("cfll", 0.1);
    FAIL() << "an undeclared key was accepted";
  } catch (const UserError& e) {
    EXPECT_NE(e.message().find("did you mean 'cfl'"), std::string::npos) << e.what();
    EXPECT_NE(e.hint().find("valid: cfl, ppe.maxIterations, ppe.solver, verbose"), std::string::npos) << e.what();
  }
  EXPECT_THROW(v.set("cfl", 2.0), UserError);               // out of range
  EXPECT_THROW(v.set("cfl", true), UserError);              // wrong type
  EXPECT_THROW(v.set("ppe.solver", std::string("cg")), UserError); // not a choice
  EXPECT_EQ(v.number("cfl"), 1.0);                          // refused values leave the value alone
  EXPECT_THROW(v.number("verbose"), InternalError);         // read with another type: a bug
  EXPECT_THROW(v.number("nothing"), InternalError);
}

TEST(Parameters, TheSchemaValidatesAndFillsDefaults) {
  YAML::Node doc = YAML::Load("cfl: 0.5\nppe:\n  solver: gmres\n");
  EXPECT_TRUE(validate(doc).empty());
  EXPECT_EQ(doc["verbose"].as<std::string>(), "false");       // filled in: the resolved configuration
  EXPECT_EQ(doc["ppe"]["maxIterations"].as<std::string>(), "100");
  const ParameterValues v = yaml::readParameters(doc, kSection);
  EXPECT_EQ(v.number("cfl"), 0.5);
  EXPECT_EQ(v.choice("ppe.solver"), "gmres");
  EXPECT_EQ(v.integer("ppe.maxIterations"), 100);

  const auto bad = validate(YAML::Load("cfl: 0\nppe:\n  solver: gmress\n  maxIterations: 1.5\n"));
  ASSERT_EQ(bad.size(), 3u);
  std::string all;
  for (const auto& e : bad) all += std::string(e.what()) + "\n";
  EXPECT_NE(all.find("solver.yaml:1:6: parametersTest.cfl: must be > 0"), std::string::npos) << all;
  EXPECT_NE(all.find("did you mean 'gmres'"), std::string::npos) << all;
  EXPECT_NE(all.find("parametersTest.ppe.maxIterations"), std::string::npos) << all;
}

TEST(Parameters, TheReferenceListsEveryDeclaredKey) {
  std::ostringstream os;
  yaml::parameterSchema(kSection).describe(os);
  const std::string ref = os.str();
  for (const char* key : {"cfl: a number > 0 and <= 1, default 0.2", "verbose:", "ppe:", "maxIterations: an integer >= 1",
                          "solver: one of: auto, gmres, bicgstab"})
    EXPECT_NE(ref.find(key), std::string::npos) << key << "\n" << ref;
}

TEST(Parameters, TwoPartsCannotDeclareOneKey) {
  EXPECT_THROW(addParameterGroup(kSection, ParameterGroup("", "again", 5).flag("verbose", true, "twice")), InternalError);
  EXPECT_THROW(addParameterGroup(kSection, ParameterGroup("ppe", "again", 5)), InternalError);
  EXPECT_THROW(ParameterGroup("x", "bad default", 0).number("a", -1.0, "", ParameterRange().atLeast(0)), InternalError);
}

TEST(Parameters, TheSolverPartsDeclareTheirKeys) {
  // Each of these is declared in the file of the part that reads it (IsphSolver.cpp, Walls.cpp,
  // PressureProjection.cpp, Shifting.cpp, HealthGuard.cpp, IsphCase.cpp).
  const ParameterValues v = ParameterValues::defaults(kSolverSection);
  EXPECT_EQ(v.number("viscousNumber"), 0.125);
  EXPECT_EQ(v.choice("wallInterpolation"), "linear");
  EXPECT_EQ(v.number("ppe.tolerance"), 1e-8);
  EXPECT_EQ(v.number("projectionTheta"), 1.0);
  EXPECT_TRUE(v.flag("shifting.enabled"));
  EXPECT_EQ(v.number("maxSpeedFactor"), 100.0);
  EXPECT_EQ(v.number("steadyStateTolerance"), 0.0);
}
