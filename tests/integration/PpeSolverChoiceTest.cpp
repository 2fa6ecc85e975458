// ppe.solver: auto (the default) resolves to GMRES with the amg preconditioner and to BiCGSTAB with the others;
// an explicit solver is kept. Checked on the log's line of active modules of a short Re = 100 cavity run (ctest
// label `integration`).
#include "sph/case/Case.hpp"
#include "sph/app/IsphCase.hpp"

#include "../support/CaseCopy.hpp"
#include "../support/StaticRegistry.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace fs = std::filesystem;
using namespace sph;

namespace {

std::string runLog(const std::string& name, const std::string& ppeLines) {
  const fs::path dir = test::caseCopy("lidDrivenCavityRe100", "ppeSolverChoice/" + name,
                                      {{"system/controlDict.yaml", {{"endTime", "endTime: 0.02"}, {"writeInterval", "writeInterval: 1"}}},
                                       {"system/solver.yaml", {{"ppe", "ppe:\n" + ppeLines}}}});
  std::ostringstream log;
  RunOptions o;
  o.progress = false;
  o.log = &log;
  runIsphCase(loadCase(dir.string()), staticRegistry(), o);
  return log.str();
}

} // namespace

TEST(PpeSolverChoice, AutoTakesGmresWithAmgAndBicgstabOtherwise) {
  const std::string amg = runLog("amgAuto", "  preconditioner: amg");
  EXPECT_NE(amg.find("ppe(GMRES(30)+amg)"), std::string::npos) << amg;
  const std::string ilu0 = runLog("ilu0Auto", "  preconditioner: ilu0");
  EXPECT_NE(ilu0.find("ppe(BiCGSTAB+ilu0)"), std::string::npos) << ilu0;
}

TEST(PpeSolverChoice, AnExplicitSolverIsKept) {
  const std::string amgBicgstab = runLog("amgBicgstab", "  preconditioner: amg\n  solver: bicgstab");
  EXPECT_NE(amgBicgstab.find("ppe(BiCGSTAB+amg)"), std::string::npos) << amgBicgstab;
  const std::string ilu0Gmres = runLog("ilu0Gmres", "  preconditioner: ilu0\n  solver: gmres");
  EXPECT_NE(ilu0Gmres.find("ppe(GMRES(30)+ilu0)"), std::string::npos) << ilu0Gmres;
}
