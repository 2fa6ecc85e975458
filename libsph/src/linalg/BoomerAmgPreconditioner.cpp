// "amg" pressure preconditioner: one V-cycle per application on the hierarchy of hypre's BoomerAMG (Falgout & Yang
// 2002; LLNL, Debian libhypre-dev; see sph/linalg/PressurePreconditioner.hpp for the settings and the diagonal
// shift). hypre sets the hierarchy up; the cycle itself is libsph's ParallelVCycle (OpenMP, the same bits on any
// thread count), because Debian's hypre runs its own on one thread.
//
// hypre is an MPI library; libsph runs it on MPI_COMM_SELF. MPI is initialised on first use when the host
// program has not done so, and finalised at exit.
#include "sph/linalg/PressurePreconditioner.hpp"
#include "sph/core/Error.hpp"
#include "sph/linalg/ParallelVCycle.hpp"
#include "BoomerAmgSettings.hpp"
#include "sph/parallel/Communicator.hpp"

#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <_hypre_parcsr_ls.h>
#include <_hypre_parcsr_mv.h>
#include <mpi.h>

#include <algorithm>
#include <cstdlib>
#include <mutex>

namespace sph {

namespace {
void ensureMpiAndHypre() {
  static std::once_flag once;
  std::call_once(once, [] {
    Communicator::initialise();
    HYPRE_Init();
  });
}

// The PPE matrix in hypre's own storage: one serial ParCSR matrix (no off-processor block) filled in place, with
// the diagonal first in every row, as hypre's set-up expects, and the other entries in column order; this is
// the layout HYPRE_IJMatrixAssemble makes from the same rows. Through the IJ interface the set-up step held four
// copies of the matrix at once (the PPE's, a column and value copy for HYPRE_IJMatrixSetValues, hypre's auxiliary
// rows and the assembled matrix): 0.5 kB per particle more at the step's peak (valgrind massif, sphBench isph 1e5).
// The diagonal is shifted by amgDiagonalShift (BoomerAmgSettings.hpp).
hypre_ParCSRMatrix* copyToParCsr(const PpeMatrix& A) {
  const auto n = HYPRE_Int(A.rows());
  const auto nonZeros = HYPRE_Int(A.nonZeros());
  HYPRE_BigInt starts[2] = {0, HYPRE_BigInt(n)};
  hypre_ParCSRMatrix* M = hypre_ParCSRMatrixCreate(MPI_COMM_SELF, n, n, starts, starts, 0, nonZeros, 0);
  hypre_CSRMatrix* diag = hypre_ParCSRMatrixDiag(M);
  // allocated here without zeroing: Initialize allocates only what is still null, with calloc, zeroing on one thread
  hypre_CSRMatrixI(diag) = hypre_TAlloc(HYPRE_Int, n + 1, HYPRE_MEMORY_HOST);
  hypre_CSRMatrixJ(diag) = hypre_TAlloc(HYPRE_Int, nonZeros, HYPRE_MEMORY_HOST);
  hypre_CSRMatrixData(diag) = hypre_TAlloc(HYPRE_Real, nonZeros, HYPRE_MEMORY_HOST);
  hypre_ParCSRMatrixInitialize(M);
  HYPRE_Int* rowStart = hypre_CSRMatrixI(diag);
  HYPRE_Int* column = hypre_CSRMatrixJ(diag);
  HYPRE_Real* value = hypre_CSRMatrixData(diag);
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const double* a = A.valuePtr();
  const double shift = amgDiagonalShift(double(n));
#pragma omp parallel for schedule(static)
  for (HYPRE_Int i = 0; i < n; ++i) {
    HYPRE_Int q = outer[i];
    rowStart[i] = q;
    for (int k = outer[i]; k < outer[i + 1]; ++k) // the diagonal
      if (inner[k] == i) { column[q] = i; value[q++] = a[k] * (1.0 + shift); }
    for (int k = outer[i]; k < outer[i + 1]; ++k) // the rest, in column order
      if (inner[k] != i) { column[q] = inner[k]; value[q++] = a[k]; }
  }
  rowStart[n] = nonZeros;
  return M; // like the assembled IJ matrix: no communication package yet (BoomerAMG's set-up makes one)
}

// A hypre CSR block as an Eigen matrix (rows as hypre orders them: the diagonal first).
ParallelVCycle::Matrix toEigen(const hypre_CSRMatrix* M) {
  const HYPRE_Int rows = hypre_CSRMatrixNumRows(M), nonZeros = hypre_CSRMatrixNumNonzeros(M);
  ParallelVCycle::Matrix E(rows, hypre_CSRMatrixNumCols(M));
  E.resizeNonZeros(nonZeros);
  std::copy(hypre_CSRMatrixI(M), hypre_CSRMatrixI(M) + rows + 1, E.outerIndexPtr());
  std::copy(hypre_CSRMatrixJ(M), hypre_CSRMatrixJ(M) + nonZeros, E.innerIndexPtr());
  std::copy(hypre_CSRMatrixData(M), hypre_CSRMatrixData(M) + nonZeros, E.valuePtr());
  return E;
}
const hypre_CSRMatrix* serialBlock(hypre_ParCSRMatrix* M) {
  SPH_CHECK(hypre_CSRMatrixNumCols(hypre_ParCSRMatrixOffd(M)) == 0, "hypre matrix with an off-processor block");
  return hypre_ParCSRMatrixDiag(M);
}

class BoomerAmgPreconditioner final : public PressurePreconditioner {
public:
  // aggressive: one level of aggressive coarsening (amg) or none (amgStandard)
  explicit BoomerAmgPreconditioner(bool aggressive) : aggressive_(aggressive) { ensureMpiAndHypre(); }

  // hypre's set-up on the shifted copy of A; its coarse levels and interpolations are copied out, and everything
  // hypre allocated is freed before the solves.
  void compute(const PpeMatrix& A) override {
    cycle_.reset();
    hypre_ParCSRMatrix* shifted = copyToParCsr(A);
    const HYPRE_BigInt last = HYPRE_BigInt(A.rows()) - 1;
    HYPRE_IJVector ij[2];
    HYPRE_ParVector par[2];
    for (int k = 0; k < 2; ++k) {
      HYPRE_IJVectorCreate(MPI_COMM_SELF, 0, last, &ij[k]);
      HYPRE_IJVectorSetObjectType(ij[k], HYPRE_PARCSR);
      HYPRE_IJVectorInitialize(ij[k]);
      HYPRE_IJVectorAssemble(ij[k]);
      HYPRE_IJVectorGetObject(ij[k], reinterpret_cast<void**>(&par[k]));
    }
    HYPRE_Solver amg = createBoomerAmg();
    // The hierarchy's settings; the smoothing is ParallelVCycle's (one forward hybrid l1-Gauss-Seidel sweep down,
    // one backward sweep up: half the work of a symmetric sweep at both, for 6.8 against 6 iterations per step at
    // 1e4 and 4.6 against 3.6 at 1e6 with hypre's cycle, and faster steps; docs/results/performance.md).
    // hypre's relaxation is set to Jacobi only so that its set-up computes no l1 norms of its own.
    HYPRE_BoomerAMGSetRelaxType(amg, 0);
    // One level of aggressive coarsening: a smaller hierarchy (the peak resident set of an ISPH step at 1e6 fell
    // from 2,175 to 2,018 B per particle) for the same step time (2.39 against 2.38 s, GMRES to 1e-8), though it
    // takes more iterations (5.8 against 4.6 per step).
    // Without it (amgStandard) the strongly anisotropic diffusion matrix of cases/anisotropicSteady (ratio 1000) took
    // 20 / 26 GMRES iterations at 1e4 / 1e5 unknowns against 51 / 84 (docs/results/anisotropicSteady.md).
    HYPRE_BoomerAMGSetAggNumLevels(amg, aggressive_ ? 1 : 0);
    HYPRE_BoomerAMGSetup(amg, reinterpret_cast<HYPRE_ParCSRMatrix>(shifted), par[0], par[1]);
    auto* data = reinterpret_cast<hypre_ParAMGData*>(amg);
    const int levels = hypre_ParAMGDataNumLevels(data);
    std::vector<ParallelVCycle::Matrix> coarse, interpolation;
    for (int l = 1; l < levels; ++l) coarse.push_back(toEigen(serialBlock(hypre_ParAMGDataAArray(data)[l])));
    for (int l = 0; l + 1 < levels; ++l) interpolation.push_back(toEigen(serialBlock(hypre_ParAMGDataPArray(data)[l])));
    const Eigen::MatrixXd coarsest(levels > 1 ? coarse.back() : toEigen(serialBlock(shifted)));
    HYPRE_BoomerAMGDestroy(amg);
    hypre_ParCSRMatrixDestroy(shifted);
    for (auto& v : ij) HYPRE_IJVectorDestroy(v);
    cycle_ = std::make_unique<ParallelVCycle>(std::move(coarse), std::move(interpolation), coarsest);
    cycle_->setFinest(A);
  }

  void useMatrix(const PpeMatrix& A) override {
    if (!cycle_ || A.rows() != cycle_->finestRows()) return compute(A);
    cycle_->setFinest(A);
  }
  void releaseMatrix() override {
    if (cycle_) cycle_->releaseFinest();
  }

  Eigen::VectorXd apply(const Eigen::VectorXd& r) const override {
    SPH_CHECK(cycle_ && cycle_->hasFinest(), "amg applied without the step's matrix (useMatrix)");
    return cycle_->apply(r);
  }

  std::string name() const override { return aggressive_ ? "amg" : "amgStandard"; }

private:
  bool aggressive_;
  std::unique_ptr<ParallelVCycle> cycle_;
};
} // namespace

std::unique_ptr<PressurePreconditioner> makeBoomerAmgPreconditioner() { return std::make_unique<BoomerAmgPreconditioner>(true); }
std::unique_ptr<PressurePreconditioner> makeStandardBoomerAmgPreconditioner() {
  return std::make_unique<BoomerAmgPreconditioner>(false);
}

} // namespace sph
