// The pressure Poisson equation of a decomposed run as one distributed system, solved by hypre's Krylov solvers
// (GMRES or BiCGSTAB) on hypre's parallel vectors.
//
// The system is the single-rank one (sph/solver/modules/PressureProjection.cpp, step 5 of IsphSolver.hpp):
// (A + c s w^T) x = b, A sparse with rows summing to zero, the rank-one term its zero-mean constraint. The caller
// gives its product (libsph's own rows and a halo exchange of x: no matrix is assembled for the Krylov solver),
// so the solve sees the one-rank system, constraint included.
//
// The preconditioner is named as on one rank (ppe.preconditioner, sph/linalg/PressurePreconditioner.hpp):
//   amg, amgStandard  one BoomerAMG V-cycle over all ranks (hypre's cycle; Falgout & Yang 2002), set up on a hypre
//                     ParCSR copy of A with its diagonal scaled by 1 + min(1e-4, 1/N) and libsph's settings
//                     (BoomerAmgSettings.hpp in libsph/src/linalg); amg coarsens its first level aggressively,
//                     amgStandard does not;
//   ilu0, ilut, twoLevel  libsph's preconditioner of that name on this rank's diagonal block (its own rows and
//                     columns; block Jacobi across the ranks). The couplings to other ranks' rows are left to the
//                     Krylov solver, so the iteration count grows with the number of ranks (measured in
//                     docs/results/decomposedRuns.md).
// A set-up is kept and reused by later solves, as on one rank: the rows must then keep their numbers on every
// rank (see invalidate()); the later matrices may differ in values and pattern.
#pragma once
#include "sph/core/Types.hpp"
#include "sph/parallel/Communicator.hpp"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace sph {

// This rank's rows of A (for a preconditioner's set-up), in any order; row k has the global number row[k], and
// the rank's numbers are first .. first + (its row count) - 1 (rank r holds the numbers after those of ranks < r).
struct DistributedRows {
  long long first = 0;            // the smallest global number of this rank's rows
  long long total = 0;            // rows over all ranks
  std::vector<long long> row;     // global number of each row
  std::vector<int> outer;         // CSR: row k holds entries outer[k] .. outer[k+1]
  std::vector<long long> column;  // global column of each entry
  std::vector<double> value;
};

struct DistributedSolveResult {
  bool converged = false;
  int iterations = 0;
  double residual = 0; // ||(A + c s w^T) x - b|| / ||b||, over all ranks
};

class DistributedPressureSolver {
public:
  // preconditioner: amg, amgStandard, ilu0, ilut or twoLevel (resolved: not auto); gmres: hypre's GMRES(restart),
  // else hypre's BiCGSTAB. Collective: every rank makes one with the same arguments.
  DistributedPressureSolver(const Communicator& comm, const std::string& preconditioner, bool gmres, int restart);
  ~DistributedPressureSolver();
  DistributedPressureSolver(const DistributedPressureSolver&) = delete;
  DistributedPressureSolver& operator=(const DistributedPressureSolver&) = delete;

  // y = (A + c s w^T) x on this rank's rows; x and y hold one value per row, at (its number - first).
  using Product = std::function<void(const double* x, double* y)>;
  // Collective. b and x by (row number - first), x the initial guess on entry; first and total as in
  // DistributedRows. refresh: set the preconditioner up on `rows`; otherwise the last set-up is used (there must
  // be one: ready()), with this solve's rows as its finest level where it takes them (needsRows()).
  DistributedSolveResult solve(const Product& product, long long first, long long total, const Eigen::VectorXd& b,
                               Eigen::VectorXd& x, double tolerance, int maxIterations, const DistributedRows* rows,
                               bool refresh);
  // Whether a solve without a refresh needs the rows: BoomerAMG smooths its finest level with the solve's matrix,
  // as libsph's one-rank amg does. With the set-up's matrix there the Re = 100 cavity took 15.4 instead of 13.0
  // GMRES iterations per step on two ranks (12.5 on one); on the periodic Taylor-Green step of sphBench the
  // counts were equal and the per-solve assembly cost 20 % of the PPE time at 1e5 and 1e6 particles.
  bool needsRows() const;
  bool ready() const;  // a set-up is there to reuse
  void invalidate();   // the rows' numbering changed (particles moved between ranks): the next solve refreshes
  // "hypre GMRES(30)+BoomerAMG", "hypre BiCGSTAB+block-Jacobi ilu0", ...
  std::string describe() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace sph
