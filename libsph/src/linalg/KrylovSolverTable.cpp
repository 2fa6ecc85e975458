// The PPE's Krylov solvers by name (see sph/linalg/KrylovSolver.hpp).
#include "sph/linalg/KrylovSolver.hpp"

namespace sph {

const SelectionTable<KrylovSolver>& krylovSolverTable() {
  static const SelectionTable<KrylovSolver> t("Krylov solver", {
      {{"auto", "gmres with the amg preconditioner, bicgstab with the others", {}}, KrylovSolver::Auto},
      {{"bicgstab", "BiCGSTAB (Bicgstab.hpp): no basis, two preconditioner applications per iteration", {}},
       KrylovSolver::Bicgstab},
      {{"gmres", "restarted flexible GMRES (Gmres.hpp): one application per iteration, a basis of `restart` vectors", {}},
       KrylovSolver::Gmres}});
  return t;
}

namespace {
const bool listed = (krylovSolverTable(), true); // in the catalogue from the start (sph/core/Selection.hpp)
} // namespace

std::vector<std::string> krylovSolverNames() { return krylovSolverTable().names(); }

bool parseKrylovSolver(const std::string& s, KrylovSolver& k) { return krylovSolverTable().lookup(s, k); }

} // namespace sph
