// The pressure Poisson equation of a decomposed run as one distributed system: hypre's ParCSR matrix (IJ
// interface), hypre's GMRES, and one BoomerAMG V-cycle per iteration as its preconditioner (Falgout & Yang 2002).
//
// The system is the single-rank one (sph/solver/modules/PressureProjection.cpp, step 5 of IsphSolver.hpp):
// (A + c s w^T) x = b, A sparse with rows summing to zero, the rank-one term its zero-mean constraint. hypre's
// GMRES runs on it with the rank-one term in its product (hypre's Krylov functions with libsph's matrix-vector
// product: the ParCSR product plus c s (w . x), w . x summed over the ranks); BoomerAMG is set up on A with its
// diagonal scaled by 1 + min(1e-4, 1/N), with the hierarchy settings of libsph's amg preconditioner
// (BoomerAmgSettings.hpp in libsph/src/linalg).
#pragma once
#include "sph/core/Types.hpp"
#include "sph/parallel/Communicator.hpp"

#include <vector>

namespace sph {

// This rank's rows of the system, in the global numbering (rank r holds the rows after those of ranks < r).
struct DistributedRows {
  long long first = 0;            // global index of this rank's first row
  long long total = 0;            // rows over all ranks
  std::vector<int> outer;         // CSR: row k holds entries outer[k] .. outer[k+1]
  std::vector<long long> column;  // global column of each entry
  std::vector<double> value;
  Eigen::VectorXd b, w, s;        // this rank's rows of b, w and s
  double c = 0;                   // the rank-one term's scale (0: none)
};

struct DistributedSolveResult {
  bool converged = false;
  int iterations = 0;
  double residual = 0; // ||(A + c s w^T) x - b|| / ||b||, over all ranks
};

// x: this rank's rows, the initial guess on entry. tolerance: relative residual; restart: GMRES(restart).
DistributedSolveResult solveDistributedPressure(const Communicator& comm, const DistributedRows& rows, Eigen::VectorXd& x,
                                                double tolerance, int maxIterations, int restart);

} // namespace sph
