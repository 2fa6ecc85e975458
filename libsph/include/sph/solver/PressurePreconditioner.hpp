// PressurePreconditioner: the preconditioner of the pressure Poisson solve, behind one small interface, so that
// the Krylov solver (BiCGSTAB, IsphSolver step 5) does not depend on which one a case chooses.
//
//   ilut  Eigen::IncompleteLUT (drop tolerance 1e-4, fill factor 3). Cheap to set up; its iteration count grows
//         like the number of particles per direction (about N^(1/2) in 2D), and its triangular solves are serial.
//   amg   hypre BoomerAMG (LLNL; Debian libhypre-dev), one V-cycle per application: HMIS coarsening,
//         extended+i interpolation, l1-Gauss-Seidel smoothing. Its iteration count stays nearly flat in N, which
//         is what the solve needs at 10^5..10^6 particles. It is set up on A with its diagonal scaled by
//         (1 + min(1e-4, 1/N)): the PPE matrix is singular (constants are its null space, closed by the zero-mean rank-one
//         term outside the matrix), and the coarsest-level direct solve of a singular matrix returns garbage.
//
//   auto  ilut up to kAutoAmgAbove unknowns, amg above. Measured (sphBench --only isph, periodic Taylor-Green,
//         same run): at N = 1e4 ilut needs 17.7 iterations and amg 6, but ilut's PPE solve is 1.7x faster; at
//         N = 1e5 ilut needs 50.7 and amg 7.3, and amg's solve is 4.1x faster. The switch sits between them.
//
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

  // The interface Eigen's iterative solvers call.
  Eigen::VectorXd solve(const Eigen::VectorXd& r) const { return apply(r); }
  Eigen::ComputationInfo info() const { return Eigen::Success; }
};

// Names accepted by makePressurePreconditioner, for the schema's "valid: ..." list.
const std::vector<std::string>& pressurePreconditionerNames();
inline constexpr Index kAutoAmgAbove = 30000;
std::string resolvePressurePreconditioner(const std::string& name, Index unknowns); // "auto" -> ilut or amg
std::unique_ptr<PressurePreconditioner> makePressurePreconditioner(const std::string& name, Index unknowns);
std::unique_ptr<PressurePreconditioner> makeIlutPreconditioner();
std::unique_ptr<PressurePreconditioner> makeBoomerAmgPreconditioner();

} // namespace sph
