// The distributed pressure solve (see sph/linalg/DistributedPressureSolve.hpp).
#include "sph/linalg/DistributedPressureSolve.hpp"
#include "sph/core/Error.hpp"
#include "BoomerAmgSettings.hpp"

#include <HYPRE.h>
#include <HYPRE_krylov.h>
#include <HYPRE_parcsr_ls.h>
#include <_hypre_parcsr_ls.h>

#include <algorithm>
#include <cmath>
#include <mutex>

namespace sph {

namespace {
// The operator hypre's GMRES is handed as its "matrix": A and the rank-one term.
struct ConstrainedParCsr {
  hypre_ParCSRMatrix* A = nullptr;
  hypre_ParCSRMatrix* shifted = nullptr; // for the preconditioner's set-up
  const Eigen::VectorXd* w = nullptr;
  const Eigen::VectorXd* s = nullptr;
  double c = 0;
  MPI_Comm comm = MPI_COMM_WORLD;
};

double* local(void* parVector) { return hypre_VectorData(hypre_ParVectorLocalVector(static_cast<hypre_ParVector*>(parVector))); }

HYPRE_Int commInfo(void* A, HYPRE_Int* id, HYPRE_Int* procs) {
  auto* op = static_cast<ConstrainedParCsr*>(A);
  MPI_Comm_rank(op->comm, id);
  MPI_Comm_size(op->comm, procs);
  return 0;
}
void* matvecCreate(void*, void*) { return nullptr; }
HYPRE_Int matvecDestroy(void*) { return 0; }
// y = alpha (A + c s w^T) x + beta y
HYPRE_Int matvec(void*, HYPRE_Complex alpha, void* A, void* x, HYPRE_Complex beta, void* y) {
  auto* op = static_cast<ConstrainedParCsr*>(A);
  double wx = 0;
  if (op->c != 0) {
    const double* xs = local(x);
    for (Index i = 0; i < op->w->size(); ++i) wx += (*op->w)[i] * xs[i];
    MPI_Allreduce(MPI_IN_PLACE, &wx, 1, MPI_DOUBLE, MPI_SUM, op->comm);
  }
  hypre_ParCSRMatrixMatvec(alpha, op->A, static_cast<hypre_ParVector*>(x), beta, static_cast<hypre_ParVector*>(y));
  if (op->c != 0) {
    double* ys = local(y);
    const double f = alpha * op->c * wx;
    for (Index i = 0; i < op->s->size(); ++i) ys[i] += f * (*op->s)[i];
  }
  return 0;
}
HYPRE_Int amgSetup(void* amg, void* A, void* b, void* x) {
  auto* op = static_cast<ConstrainedParCsr*>(A);
  return HYPRE_BoomerAMGSetup(static_cast<HYPRE_Solver>(amg), reinterpret_cast<HYPRE_ParCSRMatrix>(op->shifted),
                              static_cast<HYPRE_ParVector>(b), static_cast<HYPRE_ParVector>(x));
}
HYPRE_Int amgSolve(void* amg, void* A, void* b, void* x) {
  auto* op = static_cast<ConstrainedParCsr*>(A);
  return HYPRE_BoomerAMGSolve(static_cast<HYPRE_Solver>(amg), reinterpret_cast<HYPRE_ParCSRMatrix>(op->shifted),
                              static_cast<HYPRE_ParVector>(b), static_cast<HYPRE_ParVector>(x));
}

// An IJ matrix of the rows, the diagonal scaled by 1 + diagonalShift.
HYPRE_IJMatrix assemble(MPI_Comm comm, const DistributedRows& r, double diagonalShift) {
  const HYPRE_BigInt first = HYPRE_BigInt(r.first), last = HYPRE_BigInt(r.first + Index(r.b.size()) - 1);
  HYPRE_IJMatrix M = nullptr;
  HYPRE_IJMatrixCreate(comm, first, last, first, last, &M);
  HYPRE_IJMatrixSetObjectType(M, HYPRE_PARCSR);
  const Index n = r.b.size();
  std::vector<HYPRE_Int> sizes(static_cast<size_t>(n));
  for (Index k = 0; k < n; ++k) sizes[size_t(k)] = r.outer[size_t(k) + 1] - r.outer[size_t(k)];
  HYPRE_IJMatrixSetRowSizes(M, sizes.data());
  HYPRE_IJMatrixInitialize(M);
  std::vector<HYPRE_BigInt> rowIds(static_cast<size_t>(n)), cols(r.column.size());
  std::vector<double> values = r.value;
  for (Index k = 0; k < n; ++k) {
    rowIds[size_t(k)] = first + HYPRE_BigInt(k);
    for (int q = r.outer[size_t(k)]; q < r.outer[size_t(k) + 1]; ++q)
      if (r.column[size_t(q)] == r.first + k) values[size_t(q)] *= 1.0 + diagonalShift;
  }
  for (size_t q = 0; q < cols.size(); ++q) cols[q] = HYPRE_BigInt(r.column[q]);
  if (n > 0) HYPRE_IJMatrixSetValues(M, HYPRE_Int(n), sizes.data(), rowIds.data(), cols.data(), values.data());
  HYPRE_IJMatrixAssemble(M);
  return M;
}

HYPRE_IJVector vector(MPI_Comm comm, long long first, const Eigen::VectorXd& v) {
  HYPRE_IJVector V = nullptr;
  const HYPRE_BigInt lo = HYPRE_BigInt(first), hi = HYPRE_BigInt(first + Index(v.size()) - 1);
  HYPRE_IJVectorCreate(comm, lo, hi, &V);
  HYPRE_IJVectorSetObjectType(V, HYPRE_PARCSR);
  HYPRE_IJVectorInitialize(V);
  std::vector<HYPRE_BigInt> ids(size_t(v.size()));
  for (Index k = 0; k < v.size(); ++k) ids[size_t(k)] = lo + HYPRE_BigInt(k);
  if (v.size()) HYPRE_IJVectorSetValues(V, HYPRE_Int(v.size()), ids.data(), v.data());
  HYPRE_IJVectorAssemble(V);
  return V;
}
} // namespace

DistributedSolveResult solveDistributedPressure(const Communicator& comm, const DistributedRows& r, Eigen::VectorXd& x,
                                                double tolerance, int maxIterations, int restart) {
  static std::once_flag once;
  std::call_once(once, [] { HYPRE_Init(); });
  const Index n = r.b.size();
  SPH_CHECK(Index(r.outer.size()) == n + 1 && x.size() == n && r.w.size() == n && r.s.size() == n,
            "distributed pressure solve: inconsistent row data");
  MPI_Comm mc = comm.comm();
  HYPRE_IJMatrix Aij = assemble(mc, r, 0.0);
  HYPRE_IJMatrix Sij = assemble(mc, r, amgDiagonalShift(double(r.total)));
  HYPRE_IJVector bij = vector(mc, r.first, r.b), xij = vector(mc, r.first, x);
  ConstrainedParCsr op;
  HYPRE_ParCSRMatrix A = nullptr, S = nullptr;
  HYPRE_IJMatrixGetObject(Aij, reinterpret_cast<void**>(&A));
  HYPRE_IJMatrixGetObject(Sij, reinterpret_cast<void**>(&S));
  op.A = reinterpret_cast<hypre_ParCSRMatrix*>(A);
  op.shifted = reinterpret_cast<hypre_ParCSRMatrix*>(S);
  op.w = &r.w;
  op.s = &r.s;
  op.c = r.c;
  op.comm = mc;
  HYPRE_ParVector b = nullptr, xp = nullptr;
  HYPRE_IJVectorGetObject(bij, reinterpret_cast<void**>(&b));
  HYPRE_IJVectorGetObject(xij, reinterpret_cast<void**>(&xp));

  HYPRE_Solver amg = createBoomerAmg(); // one V-cycle (hypre's own smoothing) per application
  HYPRE_BoomerAMGSetMaxIter(amg, 1);
  HYPRE_BoomerAMGSetTol(amg, 0.0);

  hypre_GMRESFunctions* functions = hypre_GMRESFunctionsCreate(
      hypre_ParKrylovCAlloc, hypre_ParKrylovFree, commInfo, hypre_ParKrylovCreateVector, hypre_ParKrylovCreateVectorArray,
      hypre_ParKrylovDestroyVector, matvecCreate, matvec, matvecDestroy, hypre_ParKrylovInnerProd, hypre_ParKrylovCopyVector,
      hypre_ParKrylovClearVector, hypre_ParKrylovScaleVector, hypre_ParKrylovAxpy, amgSetup, amgSolve);
  auto gmres = static_cast<HYPRE_Solver>(hypre_GMRESCreate(functions));
  HYPRE_GMRESSetKDim(gmres, restart);
  HYPRE_GMRESSetMaxIter(gmres, maxIterations);
  HYPRE_GMRESSetTol(gmres, tolerance);
  HYPRE_GMRESSetAbsoluteTol(gmres, 0.0);
  HYPRE_GMRESSetLogging(gmres, 1);
  HYPRE_GMRESSetPrecond(gmres, reinterpret_cast<HYPRE_PtrToSolverFcn>(amgSolve), reinterpret_cast<HYPRE_PtrToSolverFcn>(amgSetup), amg);
  auto* matrix = reinterpret_cast<HYPRE_Matrix>(&op);
  HYPRE_GMRESSetup(gmres, matrix, reinterpret_cast<HYPRE_Vector>(b), reinterpret_cast<HYPRE_Vector>(xp));
  HYPRE_GMRESSolve(gmres, matrix, reinterpret_cast<HYPRE_Vector>(b), reinterpret_cast<HYPRE_Vector>(xp));
  DistributedSolveResult result;
  HYPRE_Int iterations = 0;
  HYPRE_GMRESGetNumIterations(gmres, &iterations);
  result.iterations = int(iterations);
  const double* xs = local(xp);
  for (Index k = 0; k < n; ++k) x[k] = xs[k];
  // the true residual, over all ranks
  {
    HYPRE_IJVector rij = vector(mc, r.first, r.b);
    HYPRE_ParVector rp = nullptr;
    HYPRE_IJVectorGetObject(rij, reinterpret_cast<void**>(&rp));
    matvec(nullptr, -1.0, &op, xp, 1.0, rp); // r = b - (A + c s w^T) x
    double rr = 0, bb = 0;
    const double* rs = local(rp);
    for (Index k = 0; k < n; ++k) rr += rs[k] * rs[k], bb += r.b[k] * r.b[k];
    rr = comm.sum(rr);
    bb = comm.sum(bb);
    result.residual = bb > 0 ? std::sqrt(rr / bb) : std::sqrt(rr);
    HYPRE_IJVectorDestroy(rij);
  }
  result.converged = result.residual <= tolerance;
  hypre_GMRESDestroy(gmres);
  HYPRE_BoomerAMGDestroy(amg);
  HYPRE_IJVectorDestroy(bij);
  HYPRE_IJVectorDestroy(xij);
  HYPRE_IJMatrixDestroy(Aij);
  HYPRE_IJMatrixDestroy(Sij);
  return result;
}

} // namespace sph
