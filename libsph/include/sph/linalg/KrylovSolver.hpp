// KrylovSolver: which Krylov method solves the PPE (ppe.solver in system/solver.yaml, declared with the other ppe
// keys in src/solver/modules/PressureProjection.cpp).
//
//   bicgstab  BiCGSTAB (sph/linalg/Bicgstab.hpp): no basis to store, two preconditioner applications per iteration
//   gmres     restarted flexible GMRES(ppe.restart) (sph/linalg/Gmres.hpp): one application per iteration, 16 B per
//             unknown and inner iteration for its basis
//   auto      GMRES with the amg preconditioner, BiCGSTAB with the others. With amg each application is a V-cycle,
//             which decides it: GMRES to 1e-8 took 19.1 against 23.2 ms per step at 1e4, 0.205 against 0.261 s at
//             1e5 and 2.30 against 3.02 s at 1e6 (sphBench isph, 1 thread; docs/results/performance.md),
//             and its few iterations keep the basis small. With ilu0, whose iterations are cheap and many,
//             BiCGSTAB needs no basis.
#pragma once
#include "sph/core/Selection.hpp"

#include <string>
#include <vector>

namespace sph {

enum class KrylovSolver { Auto, Bicgstab, Gmres };

// The solvers by name (src/linalg/KrylovSolverTable.cpp).
const SelectionTable<KrylovSolver>& krylovSolverTable();
std::vector<std::string> krylovSolverNames();
bool parseKrylovSolver(const std::string& s, KrylovSolver& k); // false for an unknown name
// Auto resolved for the preconditioner actually made (its name(): "ilu0", "amg", ...); other choices are kept.
inline KrylovSolver resolveKrylovSolver(KrylovSolver k, const std::string& preconditioner) {
  if (k != KrylovSolver::Auto) return k;
  return preconditioner == "amg" || preconditioner == "amgStandard" ? KrylovSolver::Gmres : KrylovSolver::Bicgstab;
}

} // namespace sph
