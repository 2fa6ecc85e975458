// Bicgstab: preconditioned BiCGSTAB (van der Vorst, SIAM J. Sci. Stat. Comput. 13:631, 1992) whose vector
// operations run on all OpenMP threads and still give the same bits for any thread count.
//
//   r = b - A x, r0 = r, rho = alpha = omega = 1, v = p = 0
//   repeat:  rho' = r0.r;  beta = (rho'/rho)(alpha/omega);  p = r + beta (p - omega v)
//            y = M^-1 p;  v = A y;  alpha = rho' / (r0.v);  s = r - alpha v
//            z = M^-1 s;  t = A z;  omega = (t.s)/(t.t);  x += alpha y + omega z;  r = s - omega t
//   until |r| <= tol |b| or maxIterations; when r0.r vanishes (breakdown) r0 is reset to the true residual.
// Same iteration and stopping rule as Eigen::internal::bicgstab (which the solver used before).
//
// Determinism. Every dot product is summed in fixed blocks of kBlock entries; each block is summed in four fixed
// interleaved lanes by whichever thread owns it, and the block sums are added in block order by one thread. The result therefore
// does not depend on the number of threads. Updates are fused so that each iteration makes few passes.
//
// Op needs rows() and apply(const VectorXd& x, VectorXd& y) (y = A x); Pre needs solve(r) -> VectorXd.
#pragma once
#include "sph/core/Types.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace sph {

namespace bicgstab_detail {
inline constexpr Index kBlock = 2048;

// K sums at once, sum_k f(k)[c] over [0, n) (f returns std::array<double, K>), each summed per fixed block and
// the blocks added in order (thread-count independent); one pass and one parallel region for all K.
template <int K, class F> std::array<double, K> blockedSums(Index n, F f) {
  const Index blocks = (n + kBlock - 1) / kBlock;
  std::vector<std::array<double, K>> partial(static_cast<size_t>(blocks));
#pragma omp parallel for schedule(static)
  for (Index b = 0; b < blocks; ++b) {
    // four interleaved partial sums per block (entry k goes to lane (k - block start) mod 4): four independent
    // add chains instead of one, whose latency bounded the sum (sph/core/InterleavedSum.hpp)
    std::array<std::array<double, K>, 4> s{};
    const Index end = std::min(n, (b + 1) * kBlock);
    Index k = b * kBlock;
    for (; k + 3 < end; k += 4)
      for (int lane = 0; lane < 4; ++lane) {
        const std::array<double, K> v = f(k + lane);
        for (int c = 0; c < K; ++c) s[size_t(lane)][size_t(c)] += v[size_t(c)];
      }
    for (int lane = 0; k < end; ++k, ++lane) {
      const std::array<double, K> v = f(k);
      for (int c = 0; c < K; ++c) s[size_t(lane)][size_t(c)] += v[size_t(c)];
    }
    for (int c = 0; c < K; ++c)
      partial[size_t(b)][size_t(c)] = (s[0][size_t(c)] + s[1][size_t(c)]) + (s[2][size_t(c)] + s[3][size_t(c)]);
  }
  std::array<double, K> total{};
  for (const auto& s : partial)
    for (int c = 0; c < K; ++c) total[size_t(c)] += s[size_t(c)];
  return total;
}
template <class F> double blockedSum(Index n, F f) {
  return blockedSums<1>(n, [&](Index k) { return std::array<double, 1>{f(k)}; })[0];
}
inline double dot(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return blockedSum(a.size(), [&](Index k) { return a[k] * b[k]; });
}
} // namespace bicgstab_detail

struct BicgstabResult {
  bool converged = false;
  int iterations = 0;
  double relativeResidual = 0; // |b - A x| / |b| of the recursively updated residual
};

template <class Op, class Pre>
BicgstabResult bicgstab(const Op& A, const Eigen::VectorXd& b, Eigen::VectorXd& x, const Pre& M, int maxIterations,
                        double tolerance) {
  using bicgstab_detail::dot;
  const Index n = b.size();
  BicgstabResult res;
  const double bNorm2 = dot(b, b);
  if (bNorm2 == 0) {
    x.setZero(n);
    res.converged = true;
    return res;
  }
  const double threshold = std::max(tolerance * tolerance * bNorm2, std::numeric_limits<double>::min());
  const double eps2 = std::numeric_limits<double>::epsilon() * std::numeric_limits<double>::epsilon();
  Eigen::VectorXd r(n), r0(n), v = Eigen::VectorXd::Zero(n), p = Eigen::VectorXd::Zero(n), y, z, s(n), t(n);
  auto residual = [&] { // r = b - A x
    A.apply(x, t);
#pragma omp parallel for schedule(static)
    for (Index k = 0; k < n; ++k) r[k] = b[k] - t[k];
  };
  residual();
  r0 = r;
  double r0Norm2 = dot(r0, r0), rNorm2 = r0Norm2;
  double rho = 1, alpha = 1, omega = 1;
  double rhoNext = r0Norm2; // r0.r, summed with |r|^2 at the end of each iteration
  int i = 0, restarts = 0;
  while (rNorm2 > threshold && i < maxIterations) {
    const double rhoOld = rho;
    rho = rhoNext;
    if (std::abs(rho) < eps2 * r0Norm2) { // r0 has become orthogonal to r: restart from the true residual
      residual();
      r0 = r;
      rho = r0Norm2 = dot(r, r);
      if (restarts++ == 0) i = 0;
    }
    const double beta = (rho / rhoOld) * (alpha / omega);
#pragma omp parallel for schedule(static)
    for (Index k = 0; k < n; ++k) p[k] = r[k] + beta * (p[k] - omega * v[k]);
    y = M.solve(p);
    A.apply(y, v);
    alpha = rho / dot(r0, v);
#pragma omp parallel for schedule(static)
    for (Index k = 0; k < n; ++k) s[k] = r[k] - alpha * v[k];
    z = M.solve(s);
    A.apply(z, t);
    const auto [tt, ts] = bicgstab_detail::blockedSums<2>(n, [&](Index k) {
      return std::array<double, 2>{t[k] * t[k], t[k] * s[k]};
    });
    omega = tt > 0 ? ts / tt : 0.0;
    const auto sums = bicgstab_detail::blockedSums<2>(n, [&](Index k) {
      x[k] += alpha * y[k] + omega * z[k];
      r[k] = s[k] - omega * t[k];
      return std::array<double, 2>{r[k] * r[k], r0[k] * r[k]};
    });
    rNorm2 = sums[0];
    rhoNext = sums[1];
    ++i;
  }
  res.iterations = i;
  res.relativeResidual = std::sqrt(rNorm2 / bNorm2);
  res.converged = rNorm2 <= threshold;
  return res;
}

} // namespace sph
