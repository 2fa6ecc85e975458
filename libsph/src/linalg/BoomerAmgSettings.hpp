// libsph's BoomerAMG hierarchy (hypre; private to linalg, whose sources alone see hypre's headers): the settings
// and the diagonal shift shared by the one-rank amg preconditioner (BoomerAmgPreconditioner.cpp) and the
// distributed pressure solve (DistributedPressureSolve.cpp).
#pragma once
#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>

#include <algorithm>

namespace sph {

// A BoomerAMG solver with HMIS coarsening, extended+i interpolation and strong threshold 0.25, printing nothing.
inline HYPRE_Solver createBoomerAmg() {
  HYPRE_Solver amg = nullptr;
  HYPRE_BoomerAMGCreate(&amg);
  HYPRE_BoomerAMGSetPrintLevel(amg, 0);
  HYPRE_BoomerAMGSetCoarsenType(amg, 10); // HMIS
  HYPRE_BoomerAMGSetInterpType(amg, 6);   // extended+i
  HYPRE_BoomerAMGSetStrongThreshold(amg, 0.25);
  return amg;
}

// The relative shift of the diagonal of the singular PPE matrix the hierarchy is set up on, for N unknowns. The
// singular matrix would break the coarsest-level solve. The shift's size follows the smallest non-zero eigenvalue
// of the PPE relative to its diagonal, ~ 1/N: a fixed 1e-4 gave 6, 7.3 and 23 iterations at N = 1e4, 1e5, 1e6
// (sphBench isph), because it distorts the smoothest modes at large N.
inline double amgDiagonalShift(double N) { return std::min(1e-4, 1.0 / std::max(N, 1.0)); }

} // namespace sph
