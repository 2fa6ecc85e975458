// PressurePreconditioner: the preconditioner of the pressure Poisson solve, behind one small interface, so that
// the Krylov solver (BiCGSTAB or GMRES, IsphSolver step 5) does not depend on which one a case chooses.
//
//   ilu0  incomplete LU with zero fill (IluZeroPreconditioner.cpp), rows in the order D0, D1, S: the two halves of
//         the cell-ordered rows minus S, the band of rows coupling them. D0 and D1 are factorised and solved by
//         one thread each, S serially after them; the order does not depend on the thread count. Its factors keep
//         A's pattern; a set-up costs a few ms at 10^4 unknowns. Like the others it is reused for several steps
//         (IsphSolver: every ppePreconditionerInterval steps, or when the iterations double); on the Re = 1000
//         cavity that took 13.6 instead of 11.2 iterations per step and 0.78-0.85 of the PPE time of a set-up at
//         every step (to t = 1, 2 threads, alternating runs). More iterations than ilut, but each is much cheaper.
//   ilut  Eigen::IncompleteLUT (drop tolerance 1e-4, fill factor 3, Eigen's AMD reordering). Fewer iterations
//         than ilu0, but a factorisation costs ~100 ms at 10^4 unknowns, so it is reused for several steps and
//         goes stale; slower than ilu0 in every case measured, kept for comparison.
//   amg   algebraic multigrid, one V-cycle per application, on the hierarchy of hypre's BoomerAMG (LLNL; Debian
//         libhypre-dev): HMIS coarsening (aggressive on the first level), extended+i interpolation. hypre sets the
//         hierarchy up on A with its diagonal scaled by (1 + min(1e-4, 1/N)) (the PPE matrix is singular:
//         constants are its null space, closed by the zero-mean rank-one term outside the matrix, and the
//         coarsest-level direct solve of a singular matrix returns garbage); its coarse levels and interpolations
//         are copied out and hypre's objects freed. The cycle is ParallelVCycle (sph/linalg/ParallelVCycle.hpp):
//         one forward hybrid l1-Gauss-Seidel sweep down, one backward sweep up, a dense LU on the coarsest level,
//         threaded and bit-identical for any thread count (Debian's hypre cycles on one thread: at 1e6 particles
//         its cycle takes half of a 2-thread step). Between set-ups the finest level is the step's own matrix
//         (useMatrix). ppe.solver auto takes GMRES with it. Its iteration count stays nearly flat in N, which is
//         what the solve needs at 10^5..10^6 particles.
//   amgStandard  amg without the aggressive coarsening of its first level: on the ratio-1000 anisotropic diffusion
//         matrix of cases/anisotropicSteady, 20 / 26 GMRES iterations at 1e4 / 1e5 unknowns against amg's 51 / 84.
//   twoLevel  ilu0 plus an additive coarse correction P A_c^-1 P^T on plain aggregates (TwoLevelPreconditioner.cpp):
//         the smooth error ILU(0) reduces slowly is solved on ~N/25 unknowns by sparse LU. Re = 1000 cavity, GMRES at
//         1e-2: 11.9 products per step against 16.7, 0.61-0.68 of ilu0's PPE time. Not chosen by auto: its coarse
//         problem grows with N, and at 10^6 amg is the method that scales.
//
//   auto  ilu0 up to kAutoAmgAbove unknowns in 2D (kAutoAmgAbove3D in 3D), amg above. Measured on a quiet machine
//         with the default OpenMP wait policy (sphBench --only isph --ppe ilut,ilu0,amg, periodic Taylor-Green, one
//         step, 1 / 2 threads, ilu0 in natural row order): N = 1e4: ilut 85 / 67 ms, ilu0 62 / 46 ms, amg 65 /
//         47 ms; N = 4e4: ilut 391 / 301 ms, ilu0 259 / 202 ms, amg 208 / 157 ms. On the Re = 1000 cavity (11,236
//         particles, first 0.5 L/U = 193 steps): two-domain ilu0 13.0 s on 1 thread and 8.0 s on 2 (41.5
//         iterations per step), ilut 14.3 s on 2 threads (21.2), amg 12.1 s on 2 threads (12.5).
//         In 3D the switch is at kAutoAmgAbove3D = 2e5: ilu0's iterations grow more slowly there (12.7 at 1e4,
//         22.7 at 1e5, 33 at 2e5), and on 2 threads a step took 2.55 s with ilu0 against 3.56 s with amg at 1e5,
//         5.41 s against 7.86 s at 2e5 (sphBench --dims 3 --threads 2 --only isph --ppe ilu0,amg); ilu0 also needs
//         less memory (6.9 against 9.4-9.5 kB per particle).

// Both expect the PPE rows with positive diagonals (IsphSolver assembles -Laplacian in the fluid rows), which
// is the sign convention algebraic multigrid needs (an M-matrix-like operator); ILUT is invariant to row signs.
#pragma once
#include "sph/core/Selection.hpp"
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
  // A preconditioner set up on an earlier step's matrix is told the matrix of this step's solves before them
  // (useMatrix; compute implies it), and that they are over (releaseMatrix). amg smooths its finest level with
  // that matrix and keeps no copy of its own between steps; the others keep using the matrix of their set-up.
  virtual void useMatrix(const PpeMatrix&) {}
  virtual void releaseMatrix() {}

  // The interface Eigen's iterative solvers call.
  Eigen::VectorXd solve(const Eigen::VectorXd& r) const { return apply(r); }
  Eigen::ComputationInfo info() const { return Eigen::Success; }
};

// The preconditioners by name (src/linalg/PressurePreconditioner.cpp); "auto" has no factory of its own.
using PreconditionerFactory = std::unique_ptr<PressurePreconditioner> (*)();
const SelectionTable<PreconditionerFactory>& pressurePreconditionerTable();
std::vector<std::string> pressurePreconditionerNames();
// auto: ilu0 up to these sizes, amg above (2D; 3D, where ilu0's iterations grow more slowly with N).
inline constexpr Index kAutoAmgAbove = 20000, kAutoAmgAbove3D = 200000;
Index autoAmgAbove(int dimension);
std::string resolvePressurePreconditioner(const std::string& name, Index unknowns, int dimension = 2); // "auto" -> ilu0 or amg
std::unique_ptr<PressurePreconditioner> makePressurePreconditioner(const std::string& name, Index unknowns, int dimension = 2);
std::unique_ptr<PressurePreconditioner> makeIlutPreconditioner();
std::unique_ptr<PressurePreconditioner> makeIluZeroPreconditioner();
std::unique_ptr<PressurePreconditioner> makeBoomerAmgPreconditioner();
std::unique_ptr<PressurePreconditioner> makeStandardBoomerAmgPreconditioner();
std::unique_ptr<PressurePreconditioner> makeTwoLevelPreconditioner();

} // namespace sph
