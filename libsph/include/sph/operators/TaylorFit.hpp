// TaylorFit<D, Order>: the weighted least-squares fit of a truncated Taylor expansion around particle i, the local
// solve of the models that fit derivatives instead of correcting a kernel (GMLS: Mirzaei, Schaback & Dehghan,
// IMA J. Numer. Anal. 32, 2012; Compadre's target functionals). One fit serves every derivative it contains.
//
//   phi_j - phi_i ~ sum_{1 <= |alpha| <= Order} D^alpha phi_i r_ij^alpha / alpha!
//   unknowns c_alpha = h^|alpha| D^alpha phi_i,  basis P_j = (r_ij / h)^alpha / alpha!, ordered
//     first derivatives  x, y[, z];
//     second             xx, yy[, zz], xy[, yz, zx]   (the component order of componentNames(Hessian, D));
//     third (Order 3)    2D: xxx, xxy, xyy, yyy;  3D: xxx, yyy, zzz, xxy, xxz, yyx, yyz, zzx, zzy, xyz
//   M_i = sum_j W_j P_j P_j^T,  c = M_i^-1 sum_j W_j P_j (phi_j - phi_i),  W_j the caller's weights (V_j w_ij
//   over the list's row, fit(i, cloud, nl)).
// A linear functional g . c / h^|alpha| of the coefficients is then the stencil a_ij = W_j (M_i^-1 g) . P_j / h^|alpha|,
// exact for every polynomial of degree <= Order wherever M_i is invertible: at least `size` neighbours in
// general position (Order 2: 5 in 2D, 9 in 3D; Order 3: 9 in 2D, 19 in 3D). invert() and solve() return a
// reciprocal condition number, 0 when there are fewer neighbours than unknowns, so the caller can refuse the row.
#pragma once
#include "sph/core/ReciprocalCondition.hpp"
#include "sph/neighbours/NeighbourList.hpp"

#include <Eigen/Cholesky>
#include <limits>
#include <vector>

namespace sph {

template <int D, int Order> class TaylorFit {
  static_assert(D == 2 || D == 3, "2D or 3D");
  static_assert(Order == 2 || Order == 3, "second or third order");

public:
  static constexpr int secondCount = D * (D + 1) / 2;
  static constexpr int thirdCount = D * (D + 1) * (D + 2) / 6;
  static constexpr int size = D + secondCount + (Order == 3 ? thirdCount : 0);
  static constexpr int firstSecond = D; // index of the first second-derivative coefficient
  using VecP = Eigen::Matrix<double, size, 1>;
  using MatP = Eigen::Matrix<double, size, size>;

  static void basis(const Vec<D>& d, VecP& P) {
    for (int a = 0; a < D; ++a) P[a] = d[a];
    for (int a = 0; a < D; ++a) P[D + a] = 0.5 * d[a] * d[a];
    if constexpr (D == 2) P[4] = d[0] * d[1];
    if constexpr (D == 3) {
      P[6] = d[0] * d[1];
      P[7] = d[1] * d[2];
      P[8] = d[2] * d[0];
    }
    if constexpr (Order == 3) {
      constexpr int t = D + secondCount;
      if constexpr (D == 2) {
        P[t] = d[0] * d[0] * d[0] / 6.0;
        P[t + 1] = 0.5 * d[0] * d[0] * d[1];
        P[t + 2] = 0.5 * d[0] * d[1] * d[1];
        P[t + 3] = d[1] * d[1] * d[1] / 6.0;
      } else {
        for (int a = 0; a < 3; ++a) P[t + a] = d[a] * d[a] * d[a] / 6.0;
        P[t + 3] = 0.5 * d[0] * d[0] * d[1];
        P[t + 4] = 0.5 * d[0] * d[0] * d[2];
        P[t + 5] = 0.5 * d[1] * d[1] * d[0];
        P[t + 6] = 0.5 * d[1] * d[1] * d[2];
        P[t + 7] = 0.5 * d[2] * d[2] * d[0];
        P[t + 8] = 0.5 * d[2] * d[2] * d[1];
        P[t + 9] = d[0] * d[1] * d[2];
      }
    }
  }

  // Fit over `count` neighbours, pair(k, r, W) giving the k-th one's r_ij and weight W_j: stores their scaled basis
  // and weights and assembles M_i. invH = 1 / h scales the basis. Then invert() or solve().
  template <class Pair> void fit(Index count, double invH, Pair&& pair) {
    n_ = count;
    P_.resize(size_t(n_));
    W_.resize(size_t(n_));
    M_.setZero();
    Vec<D> r;
    for (Index k = 0; k < n_; ++k) {
      VecP& P = P_[size_t(k)];
      pair(k, r, W_[size_t(k)]);
      basis(r * invH, P); // a multiply per pair: the division's latency held up the accumulation
      const VecP sP = W_[size_t(k)] * P;
      // the whole outer product, vectorised; only its lower triangle (M(b, a) += sP[a] P[b], b >= a) is kept
      M_.noalias() += P * sP.transpose();
    }
    for (int a = 0; a < size; ++a)
      for (int b = a + 1; b < size; ++b) M_(a, b) = M_(b, a);
  }
  // The fit over row i of the list, W_j = V_j w_ij.
  void fit(Index i, const ParticleCloud<D>& cloud, const NeighbourList<D>& nl) {
    const Index b = nl.begin(i);
    fit(nl.count(i), 1.0 / nl.h, [&](Index k, Vec<D>& r, double& W) {
      r = nl.rij.col(b + k);
      W = cloud.volume[nl.neighbour[size_t(b + k)]] * nl.w[b + k];
    });
  }

  // M_i^-1 (inverse()), for functionals that need many of its rows; returns M_i's exact 1-norm reciprocal
  // condition number, 0 with fewer neighbours than unknowns or a singular M_i.
  double invert() {
    inverse_ = symmetricInverse(M_); // Cholesky (sph/core/ReciprocalCondition.hpp)
    return n_ >= size ? reciprocalCondition(M_, inverse_) : 0.0;
  }
  const MatP& inverse() const { return inverse_; }

  // G = E^T M_i^-1 for a few functionals (the columns of E), by Cholesky M_i = L L^T and two triangular solves per
  // column, without invert()'s full inverse. Returns the reciprocal condition estimate (min_j L_jj / max_j L_jj)^2,
  // which bounds the 2-norm condition number's reciprocal from above, and 0 with fewer neighbours than unknowns or
  // a pivot at the rounding level (M_i singular).
  template <int C> double solve(const Eigen::Matrix<double, size, C>& E, Eigen::Matrix<double, C, size>& G) const {
    if (n_ < size) return 0.0;
    const Eigen::LLT<MatP> llt(M_);
    if (llt.info() != Eigen::Success) return 0.0;
    const auto diagonal = llt.matrixLLT().diagonal();
    const double lo = diagonal.minCoeff(), hi = diagonal.maxCoeff();
    if (!(lo > 64 * std::numeric_limits<double>::epsilon() * hi)) return 0.0;
    G = llt.solve(E).transpose();
    return (lo / hi) * (lo / hi);
  }

  // out(c, k) = scale W_k (G.row(c) . P_k) for the fitted row's k-th neighbour: the stencil of the functionals
  // G (one per row, usually rows of M_i^-1) divided by h^|alpha| through `scale`.
  template <int C, class Row> void write(const Eigen::Matrix<double, C, size>& G, double scale, Row& out) const {
    for (Index k = 0; k < n_; ++k) {
      const Eigen::Matrix<double, C, 1> s = G * P_[size_t(k)];
      const double weight = W_[size_t(k)] * scale;
      for (int c = 0; c < C; ++c) out(c, k) = weight * s[c];
    }
  }

private:
  std::vector<VecP> P_;
  std::vector<double> W_;
  MatP M_, inverse_;
  Index n_ = 0;
};

} // namespace sph
