// PressurePreconditioner: the preconditioner of the pressure Poisson solve, behind one small interface, so that
// the Krylov solver (BiCGSTAB, IsphSolver step 5) does not depend on which one a case chooses.
//
//   ilu0  incomplete LU with zero fill in the solver's (cell) row order (IluZeroPreconditioner.cpp). Its factors
//         keep A's pattern, so it is set up again at every step (a few ms at 10^4 unknowns) and is never stale.
//         More iterations than ilut, but each is much cheaper.
//   ilut  Eigen::IncompleteLUT (drop tolerance 1e-4, fill factor 3, Eigen's AMD reordering). Fewer iterations
//         than ilu0, but a factorisation costs ~100 ms at 10^4 unknowns, so it is reused for several steps and
//         goes stale; slower than ilu0 in every case measured, kept for comparison.
//   amg   hypre BoomerAMG (LLNL; Debian libhypre-dev), one V-cycle per application: HMIS coarsening,
//         extended+i interpolation, l1-Gauss-Seidel smoothing. Its iteration count stays nearly flat in N, which
//         is what the solve needs at 10^5..10^6 particles. It is set up on A with its diagonal scaled by
//         (1 + min(1e-4, 1/N)): the PPE matrix is singular (constants are its null space, closed by the zero-mean rank-one
//         term outside the matrix), and the coarsest-level direct solve of a singular matrix returns garbage.
//
//   auto  ilu0 up to kAutoAmgAbove unknowns, amg above. Measured (December 15, quiet machine, default OpenMP wait
//         policy; sphBench --only isph --ppe ilut,ilu0,amg, periodic Taylor-Green, one step, 1 / 2 threads):
//         N = 1e4: ilut 85 / 67 ms, ilu0 62 / 46 ms, amg 65 / 47 ms; N = 4e4: ilut 391 / 301 ms,
//         ilu0 259 / 202 ms, amg 208 / 157 ms. On the Re = 1000 cavity (11,236 particles, first 0.5 L/U,
//         2 threads): ilu0 10.2 s (46 iterations per step), amg 12.1 s (12.5), ilut 12.8 s (21).

// Both expect the PPE rows with positive diagonals (IsphSolver assembles -Laplacian in the fluid rows), which
// is the sign convention algebraic multigrid needs (an M-matrix-like operator); ILUT is invariant to row signs.
#pragma once
#include "sph/core/Types.hpp"

#include <Eigen/Sparse>

#include <memory>
#include <string>
#include <vector>

namespace sph {

using PpeMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;

class PressurePreconditioner {
public:
  virtual ~PressurePreconditioner() = default;
  virtual void compute(const PpeMatrix& A) = 0;                          // set up on A (may be called again)
  virtual Eigen::VectorXd apply(const Eigen::VectorXd& r) const = 0;     // z ~ A^-1 r
  virtual std::string name() const = 0;
  // true: cheap enough to set up at every step (the solver then never uses a stale one)
  virtual bool refreshEveryStep() const { return false; }

  // The interface Eigen's iterative solvers call.
  Eigen::VectorXd solve(const Eigen::VectorXd& r) const { return apply(r); }
  Eigen::ComputationInfo info() const { return Eigen::Success; }
};

// Names accepted by makePressurePreconditioner, for the schema's "valid: ..." list.
const std::vector<std::string>& pressurePreconditionerNames();
inline constexpr Index kAutoAmgAbove = 20000;
std::string resolvePressurePreconditioner(const std::string& name, Index unknowns); // "auto" -> ilut or amg
std::unique_ptr<PressurePreconditioner> makePressurePreconditioner(const std::string& name, Index unknowns);
std::unique_ptr<PressurePreconditioner> makeIlutPreconditioner();
std::unique_ptr<PressurePreconditioner> makeIluZeroPreconditioner();
std::unique_ptr<PressurePreconditioner> makeBoomerAmgPreconditioner();

} // namespace sph
