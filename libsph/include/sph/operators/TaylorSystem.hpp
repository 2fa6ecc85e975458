// TaylorSystem: the per-particle quantities of the seed's second-derivative system, shared by all the
// Taylor-based Laplacian and Hessian models (Fujioka, Tsuji & Asai; Asai et al., CMAME 415:116203, 2023).
//
// For particle i with neighbours j (r_ij = r_j - r_i, V_j volume, grad w_ij as in NeighbourList):
//   corrected gradient   L_i = [sum_j V_j grad w_ij (x) r_ij]^-1,  g~w_ij = L_i grad w_ij          (seed eqs. 1-2)
//   components m of the second derivatives, ordered 2D [xx, yy, xy], 3D [xx, yy, zz, xy, yz, zx]
//   q_ij = [x^2, y^2, xy]_ij (monomials of r_ij),  h = [phi_xx, phi_yy, 2 phi_xy]  so that
//                phi_ij = r_ij . grad phi + 1/2 q_ij . h  for a quadratic phi
//   leakage      c^m = sum_k V_k q_ik^m g~w_ik      (the corrected gradient of a quadratic is grad phi + c h / 2)
//   p_ij^m = q_ij^m - r_ij . c^m,  so  phi_ij - r_ij . g_i = 1/2 p_ij . h  exactly for every quadratic.
//   seed weight  W~_ij = V_j (r_ij . g~w_ij) / |r_ij|^4;  symmetric weight Ws_ij = V_j (r_ij . grad w_ij) / |r_ij|^2 (>= 0, uncorrected gradient)
// With any test vectors T_j and weights W_j:
//   b = 2 sum_j W_j T_j (phi_ij - r_ij . g_i) = K h,   K = sum_j W_j T_j p_j^T   (exact for every quadratic).
// A model is then a choice of (T, W) and of a coefficient vector gamma per output, out = gamma . b; it is exact
// for the quadratics h with gamma^T K h = e^T h. As a stencil (gamma fixed per particle):
//   out_i = sum_k a_ik (phi_k - phi_i),  a_ik = 2 [ W_k (gamma . T_k) - V_k g~w_ik . s ],  s = sum_j W_j (gamma . T_j) r_ij.
#pragma once
#include "sph/core/ReciprocalCondition.hpp"
#include "sph/operators/LocalStencilModel.hpp"

#include <Eigen/LU>

namespace sph {

template <int D> struct TaylorSystem {
  static constexpr int M = D * (D + 1) / 2;
  using VecM = Eigen::Matrix<double, M, 1>;
  using MatM = Eigen::Matrix<double, M, M>;

  Index n = 0;                                   // neighbour count
  Mat<D> L;                                      // corrected-gradient matrix
  double momentRcond = 1;                        // reciprocal condition estimate of sum V grad w (x) r
  // Per-neighbour arrays are views into one buffer that only grows (no allocation per particle).
  template <int R> using Cols = Eigen::Map<Eigen::Matrix<double, R, Eigen::Dynamic>>;
  using Col = Eigen::Map<Eigen::VectorXd>;
  Cols<D> gt{nullptr, D, 0};   // corrected kernel gradients g~w_ij
  Cols<D> r{nullptr, D, 0};    // r_ij
  Cols<M> q{nullptr, M, 0}, p{nullptr, M, 0}; // monomials and leakage-corrected monomials
  Col V{nullptr, 0}, Wseed{nullptr, 0}, Wsymmetric{nullptr, 0}; // V_j, W~_ij, Ws_ij
  std::vector<double> buffer;
  mutable std::vector<double> scratch;
  Eigen::Matrix<double, D, M> c;                 // leakage vectors c^m as columns

  // Gather everything for particle i. Returns false when the moment matrix is singular (then L is a
  // pseudo-inverse and the caller should treat the row as ill-conditioned).
  bool gather(Index i, const ParticleCloud<D>& cloud, const NeighbourList<D>& nl);

  // K = sum_j W_j T_j p_j^T for the given test vectors and weights.
  // (Fixed-size outer products per neighbour: a dynamic-size GEMM costs more than the work at these sizes.)
  // K = sum_j W_j T_j P_j^T for any trial vectors P (the models' systems use P = p; NAIVE2 and PART_INVERSE2
  // drop the leakage in some columns with P = q).
  template <class TM, class WV, class PM> MatM system(const TM& T, const WV& W, const PM& P) const {
    MatM K = MatM::Zero();
    for (Index k = 0; k < n; ++k) K.noalias() += (W[k] * T.col(k)) * P.col(k).transpose();
    return K;
  }
  template <class TM, class WV> MatM system(const TM& T, const WV& W) const { return system(T, W, p); }
  // Write a_ik for coefficient vector gamma into component `comp` of the row.
  template <class TM, class Row>
  void writeStencil(const TM& T, const Col& W, const VecM& gamma, Row& out, int comp) const {
    if (scratch.size() < size_t(n)) scratch.resize(size_t(2 * n));
    Col t(scratch.data(), n);
    Vec<D> s = Vec<D>::Zero();
    for (Index k = 0; k < n; ++k) {
      t[k] = W[k] * gamma.dot(T.col(k)); // W_j (gamma . T_j)
      s.noalias() += t[k] * r.col(k);
    }
    for (Index k = 0; k < n; ++k) out(comp, k) = 2.0 * (t[k] - V[k] * gt.col(k).dot(s));
  }

  // Selection vector e of an output component in h = [phi_xx, phi_yy, (phi_zz), 2phi_xy, (2phi_yz, 2phi_zx)].
  static VecM laplacianSelector() {
    VecM e = VecM::Zero();
    e.template head<D>().setOnes();
    return e;
  }
  static VecM hessianSelector(int component) { // component order as componentNames(Hessian, D)
    VecM e = VecM::Zero();
    e[component] = component < D ? 1.0 : 0.5;
    return e;
  }
};

// Solve K^T Gamma = E (one column per output component). Returns false (Gamma untouched) when K's reciprocal
// condition number (1-norm, sph/core/ReciprocalCondition.hpp) is below minRcond or the result is not finite;
// `rcond` receives it.
template <int D, class EM>
bool solveTransposed(const typename TaylorSystem<D>::MatM& K, const EM& E, EM& Gamma, double minRcond, double& rcond) {
  using MatM = typename TaylorSystem<D>::MatM;
  const MatM Kt = K.transpose();
  const MatM inverse = smallInverse(Kt);
  rcond = reciprocalCondition(Kt, inverse);
  if (!(rcond >= minRcond) || !std::isfinite(rcond)) return false;
  const EM g = inverse * E;
  if (!g.allFinite()) return false;
  Gamma = g;
  return true;
}

} // namespace sph
