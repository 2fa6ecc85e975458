// "amg" pressure preconditioner: one BoomerAMG V-cycle of hypre (Falgout & Yang 2002; LLNL, Debian libhypre-dev)
// per application (see sph/solver/PressurePreconditioner.hpp for the settings and the diagonal shift).
//
// hypre is an MPI library; libsph runs it on MPI_COMM_SELF. MPI is initialised on first use when the host
// program has not done so, and finalised at exit.
#include "sph/solver/PressurePreconditioner.hpp"
#include "sph/core/Error.hpp"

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
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) {
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
      std::atexit([] {
        int finalised = 0;
        MPI_Finalized(&finalised);
        if (!finalised) MPI_Finalize();
      });
    }
    HYPRE_Init();
  });
}

// The PPE matrix in hypre's own storage: one serial ParCSR matrix (no off-processor block) filled in place, with
// the diagonal first in every row, as hypre's smoothers expect, and the other entries in column order; this is
// the layout HYPRE_IJMatrixAssemble makes from the same rows. Through the IJ interface the set-up step held four
// copies of the matrix at once (the PPE's, a column and value copy for HYPRE_IJMatrixSetValues, hypre's auxiliary
// rows and the assembled matrix): 0.5 kB per particle more at the step's peak (valgrind massif, sphBench isph 1e5).
//
// Diagonal shift: the singular PPE matrix would break the coarsest-level solve. Its size follows the smallest
// non-zero eigenvalue of the PPE relative to its diagonal, ~ 1/N: a fixed 1e-4 gave 6, 7.3 and 23 iterations at
// N = 1e4, 1e5, 1e6 (sphBench isph), because it distorts the smoothest modes at large N.
hypre_ParCSRMatrix* copyToParCsr(const PpeMatrix& A) {
  const auto n = HYPRE_Int(A.rows());
  const auto nonZeros = HYPRE_Int(A.nonZeros());
  HYPRE_BigInt starts[2] = {0, HYPRE_BigInt(n)};
  hypre_ParCSRMatrix* M = hypre_ParCSRMatrixCreate(MPI_COMM_SELF, n, n, starts, starts, 0, nonZeros, 0);
  hypre_CSRMatrix* diag = hypre_ParCSRMatrixDiag(M);
  // Allocated here without zeroing (Initialize allocates only what is still null, with calloc, whose zeroing of
  // 0.25 GB at 1e6 particles ran on one thread; sphBench isph 1e6, 2 threads: 1.74 against 1.64 s per step)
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
  const double shift = std::min(1e-4, 1.0 / double(std::max<HYPRE_Int>(n, 1)));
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

// A in hypre's ParCSR form without a copy: hypre's arrays are A's own, when A is compressed and every row starts
// with its diagonal (IsphSolver assembles that layout when the preconditioner asks for it). nullptr otherwise.
hypre_ParCSRMatrix* viewAsParCsr(const PpeMatrix& A) {
  const auto n = HYPRE_Int(A.rows());
  if (!A.isCompressed()) return nullptr;
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  for (HYPRE_Int i = 0; i < n; ++i)
    if (outer[i] == outer[i + 1] || inner[outer[i]] != i) return nullptr;
  HYPRE_BigInt starts[2] = {0, HYPRE_BigInt(n)};
  hypre_ParCSRMatrix* M = hypre_ParCSRMatrixCreate(MPI_COMM_SELF, n, n, starts, starts, 0, HYPRE_Int(A.nonZeros()), 0);
  hypre_CSRMatrix* diag = hypre_ParCSRMatrixDiag(M);
  hypre_CSRMatrixI(diag) = const_cast<int*>(outer); // hypre reads them only
  hypre_CSRMatrixJ(diag) = const_cast<int*>(inner);
  hypre_CSRMatrixData(diag) = const_cast<double*>(A.valuePtr());
  hypre_CSRMatrixOwnsData(diag) = 0;
  hypre_ParCSRMatrixInitialize(M); // the (empty) off-processor block
  return M;
}
// hypre frees a CSR matrix's row starts even when it does not own the data: a view gives its arrays back first.
void destroyView(hypre_ParCSRMatrix* M) {
  hypre_CSRMatrix* diag = hypre_ParCSRMatrixDiag(M);
  hypre_CSRMatrixI(diag) = nullptr;
  hypre_CSRMatrixJ(diag) = nullptr;
  hypre_CSRMatrixData(diag) = nullptr;
  hypre_ParCSRMatrixDestroy(M);
}

class BoomerAmgPreconditioner final : public PressurePreconditioner {
public:
  BoomerAmgPreconditioner() { ensureMpiAndHypre(); }
  ~BoomerAmgPreconditioner() override { release(); }

  void compute(const PpeMatrix& A) override {
    release();
    n_ = HYPRE_BigInt(A.rows());
    const HYPRE_BigInt last = n_ - 1;
    matrix_ = copyToParCsr(A);
    for (auto* v : {&rhs_, &sol_}) {
      HYPRE_IJVectorCreate(MPI_COMM_SELF, 0, last, &v->ij);
      HYPRE_IJVectorSetObjectType(v->ij, HYPRE_PARCSR);
      HYPRE_IJVectorInitialize(v->ij);
      HYPRE_IJVectorAssemble(v->ij);
      HYPRE_IJVectorGetObject(v->ij, reinterpret_cast<void**>(&v->par));
    }
    HYPRE_BoomerAMGCreate(&amg_);
    HYPRE_BoomerAMGSetPrintLevel(amg_, 0);
    HYPRE_BoomerAMGSetMaxIter(amg_, 1); // one V-cycle: a preconditioner
    HYPRE_BoomerAMGSetTol(amg_, 0.0);
    HYPRE_BoomerAMGSetCoarsenType(amg_, 10); // HMIS
    HYPRE_BoomerAMGSetInterpType(amg_, 6);   // extended+i
    // l1-scaled Gauss-Seidel, one forward sweep on the way down and one backward sweep on the way up (hypre relax
    // types 13 and 14) instead of a symmetric (forward + backward) sweep at both (type 8): half the smoothing
    // work per V-cycle. The V-cycle is then not symmetric, which GMRES and BiCGSTAB do not need. sphBench isph,
    // GMRES to 1e-8 after 3 untimed steps: 6.8 against 6 iterations per step at 1e4 and 4.6 against 3.6 at 1e6,
    // but each step faster, 18.7 against 20.6 ms at 1e4 and 2.39 against 2.46 s at 1e6 on 1 thread, 1.70 against
    // 1.84 s at 1e6 on 2 (docs/results/performance.md, round 9). The coarsest level keeps the direct solve.
    HYPRE_BoomerAMGSetCycleRelaxType(amg_, 13, 1);
    HYPRE_BoomerAMGSetCycleRelaxType(amg_, 14, 2);
    HYPRE_BoomerAMGSetCycleRelaxType(amg_, 9, 3);
    HYPRE_BoomerAMGSetStrongThreshold(amg_, 0.25);
    // One level of aggressive coarsening: a smaller hierarchy (the peak resident set of an ISPH step at 1e6 fell
    // from 2,175 to 2,018 B per particle) for the same step time (2.39 against 2.38 s, GMRES to 1e-8), though it
    // takes more iterations (5.8 against 4.6 per step).
    HYPRE_BoomerAMGSetAggNumLevels(amg_, 1);
    HYPRE_BoomerAMGSetup(amg_, reinterpret_cast<HYPRE_ParCSRMatrix>(matrix_), rhs_.par, sol_.par);
    // the shifted copy was for the set-up (the coarse levels); the solves can take A itself
    if (hypre_ParCSRMatrix* view = viewAsParCsr(A)) {
      releaseMatrix();
      matrix_ = view;
      matrixIsView_ = true;
    }
  }

  // The finest level of the V-cycle is the matrix passed to HYPRE_BoomerAMGSolve (hypre keeps the set-up's
  // coarse levels, interpolation and l1 row norms), so a step between set-ups hands hypre its own matrix.
  void useMatrix(const PpeMatrix& A) override {
    if (!amg_ || HYPRE_BigInt(A.rows()) != n_) return compute(A);
    releaseMatrix();
    matrix_ = viewAsParCsr(A);
    matrixIsView_ = matrix_ != nullptr;
    if (!matrix_) matrix_ = copyToParCsr(A);
  }
  void releaseMatrix() override {
    if (!matrix_) return;
    if (matrixIsView_) destroyView(matrix_);
    else hypre_ParCSRMatrixDestroy(matrix_);
    matrix_ = nullptr;
    matrixIsView_ = false;
    if (amg_) hypre_ParAMGDataAArray(reinterpret_cast<hypre_ParAMGData*>(amg_))[0] = nullptr; // it pointed there
  }

  Eigen::VectorXd apply(const Eigen::VectorXd& r) const override {
    double* b = hypre_VectorData(hypre_ParVectorLocalVector(reinterpret_cast<hypre_ParVector*>(rhs_.par)));
    double* x = hypre_VectorData(hypre_ParVectorLocalVector(reinterpret_cast<hypre_ParVector*>(sol_.par)));
    std::copy(r.data(), r.data() + r.size(), b);
    std::fill(x, x + n_, 0.0);
    SPH_CHECK(matrix_, "amg applied without the step's matrix (useMatrix)");
    HYPRE_BoomerAMGSolve(amg_, reinterpret_cast<HYPRE_ParCSRMatrix>(matrix_), rhs_.par, sol_.par);
    return Eigen::Map<const Eigen::VectorXd>(x, Eigen::Index(n_));
  }

  std::string name() const override { return "amg"; }
  bool takesDiagonalFirstRows() const override { return true; }

private:
  struct Vector {
    HYPRE_IJVector ij = nullptr;
    HYPRE_ParVector par = nullptr;
  };
  void release() {
    if (amg_) HYPRE_BoomerAMGDestroy(amg_);
    amg_ = nullptr;
    releaseMatrix();
    for (auto* v : {&rhs_, &sol_})
      if (v->ij) HYPRE_IJVectorDestroy(v->ij);
    rhs_ = sol_ = Vector{};
  }
  HYPRE_BigInt n_ = 0;
  hypre_ParCSRMatrix* matrix_ = nullptr; // the matrix of the current solves (finest level): a copy or a view
  bool matrixIsView_ = false;
  Vector rhs_, sol_;
  HYPRE_Solver amg_ = nullptr;
};
} // namespace

std::unique_ptr<PressurePreconditioner> makeBoomerAmgPreconditioner() {
  return std::make_unique<BoomerAmgPreconditioner>();
}

} // namespace sph
