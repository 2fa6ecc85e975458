// Gmres: right-preconditioned restarted GMRES(m) in its flexible form (Saad, SIAM J. Sci. Comput. 14:461, 1993;
// Saad & Schultz, SIAM J. Sci. Stat. Comput. 7:856, 1986), for the pressure Poisson equation at a loose tolerance.
//
//   r = b - A x, beta = |r|, v_0 = r / beta, g = beta e_0
//   for j = 0 .. m-1:  z_j = M^-1 v_j;  w = A z_j
//                      h_ij = v_i . w (i <= j, all in one pass);  w -= sum_i h_ij v_i   (classical Gram-Schmidt,
//                      repeated once when |w| fell below 1/2 of its length before: CGS2, Giraud et al. 2005)
//                      h_{j+1,j} = |w|;  v_{j+1} = w / h_{j+1,j};  Givens rotations keep |g_{j+1}| = |b - A x_j|
//   until |g_{j+1}| <= tol |b|;  then x += Z y with H y = g (upper triangular)
// and restart from the true residual after m inner steps.
//
// Why beside BiCGSTAB. GMRES minimises the residual over the Krylov space, so it reaches a loose tolerance (the
// Re = 1000 cavity solves to 1e-2) in fewer products with A and M^-1 than BiCGSTAB, which spends two of each per
// iteration. It pays with m + 1 stored basis vectors and m preconditioned ones (16 (m + 1) bytes per unknown),
// and an orthogonalisation whose cost grows with j. `iterations` counts products with A (BiCGSTAB's count two
// per iteration).
//
// Determinism: every dot product goes through bicgstab_detail's fixed blocks (four interleaved lanes in each), so
// the bits do not depend on the number of threads. Op needs rows() and apply(x, y); Pre needs solve(r) -> VectorXd (as for bicgstab).
#pragma once
#include "sph/core/InterleavedSum.hpp"
#include "sph/linalg/Bicgstab.hpp"

#include <cmath>
#include <vector>

namespace sph {

namespace gmres_detail {
// h[c] = sum_k V[c][k] w[k] for c < count, and h[count] = |w|^2, each summed in the fixed blocks of
// bicgstab_detail (one parallel region).
inline std::vector<double> projections(const std::vector<Eigen::VectorXd>& V, int count, const Eigen::VectorXd& w) {
  using bicgstab_detail::kBlock;
  const Index n = w.size(), blocks = (n + kBlock - 1) / kBlock;
  const size_t stride = size_t(count) + 1;
  std::vector<double> partial(size_t(blocks) * stride, 0.0);
#pragma omp parallel for schedule(static)
  for (Index b = 0; b < blocks; ++b) {
    const Index begin = b * kBlock, end = std::min(n, begin + kBlock);
    for (int c = 0; c <= count; ++c) {
      const double* v = c < count ? V[size_t(c)].data() : w.data();
      partial[size_t(b) * stride + size_t(c)] = interleavedSum(begin, end, [&](Index k) { return v[k] * w[k]; });
    }
  }
  std::vector<double> h(stride, 0.0);
  for (Index b = 0; b < blocks; ++b)
    for (size_t c = 0; c < stride; ++c) h[c] += partial[size_t(b) * stride + c];
  return h;
}
// w -= sum_{c < count} h[c] V[c]; returns |w|^2 of the result. Block by block (one axpy per basis vector on a
// block that stays in L1), the squares summed per block and the blocks in order, as bicgstab_detail sums.
inline double subtractProjections(const std::vector<Eigen::VectorXd>& V, const std::vector<double>& h, int count,
                                  Eigen::VectorXd& w) {
  using bicgstab_detail::kBlock;
  const Index n = w.size(), blocks = (n + kBlock - 1) / kBlock;
  std::vector<double> partial(size_t(blocks), 0.0);
#pragma omp parallel for schedule(static)
  for (Index b = 0; b < blocks; ++b) {
    const Index begin = b * kBlock, end = std::min(n, begin + kBlock);
    double* x = w.data();
    for (int c = 0; c < count; ++c) {
      const double* v = V[size_t(c)].data();
      const double a = h[size_t(c)];
      for (Index k = begin; k < end; ++k) x[k] -= a * v[k];
    }
    partial[size_t(b)] = interleavedSum(begin, end, [&](Index k) { return x[k] * x[k]; });
  }
  double total = 0;
  for (double s : partial) total += s;
  return total;
}
} // namespace gmres_detail

template <class Op, class Pre>
BicgstabResult gmres(const Op& A, const Eigen::VectorXd& b, Eigen::VectorXd& x, const Pre& M, int maxIterations,
                     double tolerance, int restart = 30) {
  using bicgstab_detail::dot;
  const Index n = b.size();
  const int m = std::max(1, restart);
  BicgstabResult res;
  const double bNorm = std::sqrt(dot(b, b));
  if (bNorm == 0) {
    x.setZero(n);
    res.converged = true;
    return res;
  }
  const double threshold = tolerance * bNorm;
  std::vector<Eigen::VectorXd> V, Z;
  V.reserve(size_t(m) + 1);
  Z.reserve(size_t(m));
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m + 1, m); // rotated to upper triangular as it is filled
  Eigen::VectorXd g(m + 1), cs(m), sn(m), w(n);
  double residual = 0;
  int total = 0;
  while (true) {
    A.apply(x, w); // true residual at every (re)start
#pragma omp parallel for schedule(static)
    for (Index k = 0; k < n; ++k) w[k] = b[k] - w[k];
    residual = std::sqrt(dot(w, w));
    if (residual <= threshold || total >= maxIterations || !std::isfinite(residual)) break;
    V.clear();
    Z.clear();
    V.push_back(w / residual);
    g.setZero();
    g[0] = residual;
    int j = 0;
    for (; j < m && total < maxIterations; ++j) {
      Z.push_back(M.solve(V[size_t(j)]));
      A.apply(Z[size_t(j)], w);
      ++total;
      std::vector<double> h = gmres_detail::projections(V, j + 1, w); // and |w|^2 last
      double norm2 = gmres_detail::subtractProjections(V, h, j + 1, w);
      if (norm2 < 0.25 * h[size_t(j) + 1]) { // cancellation (|w| fell below half): orthogonalise once more
        const std::vector<double> h2 = gmres_detail::projections(V, j + 1, w);
        norm2 = gmres_detail::subtractProjections(V, h2, j + 1, w);
        for (int i = 0; i <= j; ++i) h[size_t(i)] += h2[size_t(i)];
      }
      const double hNext = std::sqrt(norm2);
      for (int i = 0; i <= j; ++i) H(i, j) = h[size_t(i)];
      for (int i = 0; i < j; ++i) { // earlier rotations
        const double a = H(i, j), c = H(i + 1, j);
        H(i, j) = cs[i] * a + sn[i] * c;
        H(i + 1, j) = -sn[i] * a + cs[i] * c;
      }
      const double d = std::hypot(H(j, j), hNext);
      cs[j] = d > 0 ? H(j, j) / d : 1.0;
      sn[j] = d > 0 ? hNext / d : 0.0;
      H(j, j) = d;
      g[j + 1] = -sn[j] * g[j];
      g[j] = cs[j] * g[j];
      residual = std::abs(g[j + 1]);
      if (residual <= threshold || !(hNext > 0)) { ++j; break; }
      V.push_back(w / hNext);
    }
    // x += Z y, H(0:j, 0:j) y = g(0:j)
    Eigen::VectorXd y = H.topLeftCorner(j, j).triangularView<Eigen::Upper>().solve(g.head(j));
#pragma omp parallel for schedule(static)
    for (Index k = 0; k < n; ++k) {
      double s = x[k];
      for (int i = 0; i < j; ++i) s += y[i] * Z[size_t(i)][k];
      x[k] = s;
    }
    if (residual <= threshold && j < m) { // converged inside this cycle: the estimate is |b - A x| in exact arithmetic
      break;
    }
  }
  res.iterations = total;
  res.relativeResidual = residual / bNorm;
  res.converged = residual <= threshold;
  return res;
}

} // namespace sph
