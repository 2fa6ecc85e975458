// ParallelVCycle (see sph/linalg/ParallelVCycle.hpp for the cycle and the smoother).
#include "sph/linalg/ParallelVCycle.hpp"

#include "sph/core/Error.hpp"

#include <algorithm>
#include <cmath>
#include <omp.h>

namespace sph {

namespace {
// Rows from which a level's loops use threads; below, a level fits in cache and a parallel region costs more than
// it saves. The split into halves does not depend on it, so neither do the bits.
constexpr Eigen::Index kParallelRows = 4000;
int halvesThreads(Eigen::Index n) { return n > kParallelRows ? std::min(2, omp_get_max_threads()) : 1; }
} // namespace

ParallelVCycle::ParallelVCycle(std::vector<Matrix> coarse, std::vector<Matrix> interpolation,
                               const Eigen::MatrixXd& coarsestDense)
    : coarse_(std::move(coarse)), interpolation_(std::move(interpolation)) {
  SPH_CHECK(coarse_.size() == interpolation_.size(), "V-cycle: " << coarse_.size() << " coarse levels and "
                                                                 << interpolation_.size() << " interpolations");
  const size_t L = coarse_.size() + 1;
  smoother_.resize(L);
  residual_.resize(L);
  copy_.resize(L);
  coarseF_.resize(L);
  coarseX_.resize(L);
  for (size_t l = 1; l < L; ++l) smoother_[l] = makeSmoother(coarse_[l - 1]);
  coarsest_.compute(coarsestDense);
}

void ParallelVCycle::setFinest(const Matrix& A0) {
  if (!interpolation_.empty())
    SPH_CHECK(A0.rows() == interpolation_[0].rows(), "V-cycle: finest matrix of " << A0.rows() << " rows for an interpolation of "
                                                                                  << interpolation_[0].rows());
  finest_ = &A0;
  smoother_[0] = makeSmoother(A0);
}

ParallelVCycle::Smoother ParallelVCycle::makeSmoother(const Matrix& A) {
  Smoother s;
  const Eigen::Index n = A.rows();
  s.half = n / 2;
  s.inverseL1.resize(n);
#pragma omp parallel for schedule(static)
  for (Eigen::Index i = 0; i < n; ++i) {
    const bool lower = i < s.half;
    double d = 0, other = 0;
    for (Matrix::InnerIterator it(A, i); it; ++it) {
      if (it.col() == i) d += it.value();
      else if ((it.col() < s.half) != lower) other += std::abs(it.value());
    }
    const double l1 = d + other;
    s.inverseL1[i] = l1 != 0 ? 1.0 / l1 : 0.0;
  }
  return s;
}

// One Gauss-Seidel sweep inside each half, the other half as it was before the sweep: the first half is swept in
// x itself, whose second half stays untouched meanwhile; the second half in `copy`, a copy of x made before the
// sweep, whose first half is therefore the old one. Then the second half is copied back. No branch per entry.
void ParallelVCycle::sweep(const Matrix& A, const Smoother& s, const Eigen::VectorXd& f, Eigen::VectorXd& x,
                           Eigen::VectorXd& copy, bool forward) {
  const Eigen::Index n = A.rows();
  copy = x;
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const double* a = A.valuePtr();
  const bool compressed = A.isCompressed();
  const int* nnz = A.innerNonZeroPtr();
  const double* b = f.data();
  const double* w = s.inverseL1.data();
#pragma omp parallel for schedule(static, 1) num_threads(halvesThreads(n))
  for (int part = 0; part < 2; ++part) {
    const Eigen::Index lo = part == 0 ? 0 : s.half, hi = part == 0 ? s.half : n;
    double* y = part == 0 ? x.data() : copy.data();
    for (Eigen::Index k = 0; k < hi - lo; ++k) {
      const Eigen::Index i = forward ? lo + k : hi - 1 - k;
      const int end = compressed ? outer[i + 1] : outer[i] + nnz[i];
      double r = b[i];
      for (int q = outer[i]; q < end; ++q) r -= a[q] * y[inner[q]];
      y[i] += r * w[i];
    }
  }
  std::copy(copy.data() + s.half, copy.data() + n, x.data() + s.half);
}

void ParallelVCycle::cycle(int level, const Eigen::VectorXd& f, Eigen::VectorXd& x) const {
  if (level == int(coarse_.size())) { // coarsest
    x = coarsest_.solve(f);
    return;
  }
  const Matrix& A = matrix(level);
  const Smoother& s = smoother_[size_t(level)];
  const Eigen::Index n = A.rows();
  x.setZero(n);
  Eigen::VectorXd& copy = copy_[size_t(level)];
  sweep(A, s, f, x, copy, true);
  Eigen::VectorXd& r = residual_[size_t(level)];
  r.resize(n);
  const bool parallel = n > kParallelRows;
#pragma omp parallel for schedule(static) if (parallel)
  for (Eigen::Index i = 0; i < n; ++i) {
    double v = f[i];
    for (Matrix::InnerIterator it(A, i); it; ++it) v -= it.value() * x[it.index()];
    r[i] = v;
  }
  // f_c = P^T r as two partial sums over the fixed halves of the fine rows, added in that order: P^T is not stored
  const Matrix& P = interpolation_[size_t(level)];
  Eigen::VectorXd& fc = coarseF_[size_t(level)];
  Eigen::VectorXd& xc = coarseX_[size_t(level)];
  Eigen::VectorXd& upper = copy_[size_t(level)]; // free until the post-smoothing
  fc.setZero(P.cols());
  upper.setZero(P.cols());
  const Eigen::Index half = s.half;
#pragma omp parallel for schedule(static, 1) num_threads(halvesThreads(n))
  for (int part = 0; part < 2; ++part) {
    double* sum = part == 0 ? fc.data() : upper.data();
    for (Eigen::Index i = part == 0 ? 0 : half; i < (part == 0 ? half : n); ++i)
      for (Matrix::InnerIterator it(P, i); it; ++it) sum[it.index()] += it.value() * r[i];
  }
  fc += upper;
  cycle(level + 1, fc, xc);
#pragma omp parallel for schedule(static) if (parallel)
  for (Eigen::Index i = 0; i < n; ++i) {
    double v = 0;
    for (Matrix::InnerIterator it(P, i); it; ++it) v += it.value() * xc[it.index()];
    x[i] += v;
  }
  sweep(A, s, f, x, copy, false);
}

Eigen::VectorXd ParallelVCycle::apply(const Eigen::VectorXd& f) const {
  SPH_CHECK(finest_ || coarse_.empty(), "V-cycle applied without its finest matrix (setFinest)");
  Eigen::VectorXd x;
  cycle(0, f, x);
  return x;
}

} // namespace sph
