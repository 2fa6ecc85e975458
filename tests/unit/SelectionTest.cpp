// The run-time selection table (sph/core/Selection.hpp) that every selectable kind uses.
#include "sph/boundary/BoundaryConditionTable.hpp"
#include "sph/case/Case.hpp"
#include "sph/linalg/KrylovSolver.hpp"
#include "sph/linalg/PressurePreconditioner.hpp"
#include "sph/solver/StepModule.hpp"

#include <gtest/gtest.h>

#include <set>

using namespace sph;

TEST(Selection, UnknownNamesGetTheClosestAndTheValidOnes) {
  try {
    kernelTable().get("wendlandC3");
    FAIL() << "an unknown kernel was accepted";
  } catch (const UserError& e) {
    EXPECT_EQ(e.message(), "unknown kernel 'wendlandC3', did you mean 'wendlandC2'?");
    EXPECT_EQ(e.hint(), "valid: cubicSpline, quinticSpline, wendlandC2, wendlandC4");
  }
  try {
    makePressurePreconditioner("ilu1", 100);
    FAIL() << "an unknown preconditioner was accepted";
  } catch (const UserError& e) {
    EXPECT_NE(e.message().find("did you mean 'ilu0'"), std::string::npos) << e.what();
  }
  // nothing close: no guess
  EXPECT_EQ(krylovSolverTable().unknown("multigrid"), "unknown Krylov solver 'multigrid'");
}

TEST(Selection, NamesMapToTheirPayloads) {
  KernelType k = KernelType::CubicSpline;
  ASSERT_TRUE(parseKernel("wendlandC4", k));
  EXPECT_EQ(k, KernelType::WendlandC4);
  EXPECT_EQ(kernelName(KernelType::QuinticSpline), "quinticSpline");
  EXPECT_FALSE(parseKernel("gauss", k));
  EXPECT_EQ(applicationTable().get("isph").payload, Application::Isph);
  EXPECT_EQ(makePressurePreconditioner("auto", 100)->name(), "ilu0");
}

TEST(Selection, ATableRefusesTwoEntriesOfOneName) {
  SelectionTable<int> t("test kind");
  t.add({"a", "first", {}}, 1);
  EXPECT_THROW(t.add({"a", "again", {}}, 2), InternalError);
  EXPECT_THROW(t.add({"", "nameless", {}}, 3), InternalError);
  EXPECT_EQ(t.names(), std::vector<std::string>{"a"});
}

TEST(Selection, EveryKindIsInTheCatalogue) {
  std::set<std::string> kinds;
  for (const auto& k : selectionKinds()) kinds.insert(k.kind);
  for (const char* k : {"kernel", "neighbour search", "Krylov solver", "pressure preconditioner", "boundary condition",
                        "step module", "application"})
    EXPECT_TRUE(kinds.count(k)) << k;
  for (const auto& k : selectionKinds())
    for (const auto& e : k.entries()) EXPECT_FALSE(e.description.empty()) << k.kind << " " << e.name;
}
