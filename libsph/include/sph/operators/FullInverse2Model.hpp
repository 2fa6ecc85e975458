// FullInverse2Model: FULL_INVERSE2 and FULL_INVERSE2_HESSIAN, the seed's second-order Taylor-consistent model
// (Fujioka, Tsuji & Asai; Asai et al., CMAME 415:116203, 2023, eqs. 3-6).
//
//   K_i = sum_j W~_ij q_ij p_ij^T   (3x3 in 2D, 6x6 in 3D, not symmetric),  b_i = 2 sum_j W~_ij q_ij (phi_ij - r_ij . g_i)
//   K_i h_i = b_i,  h = [phi_xx, phi_yy, 2 phi_xy];  Laplacian = e^T K^-1 b, e = (1, 1, 0); every Hessian entry likewise.
// Exact for every quadratic on any cloud where K is invertible (see TaylorSystem.hpp for the derivation).
//
// Ill-conditioned rows. The seed's K is a Petrov-Galerkin matrix (test vectors q, trial vectors p = q - r.c).
// Where the corrected-gradient leakage c is large — at the edge of a cloud (truncated support) and under strong
// disorder — K departs from symmetry and its solve amplifies the Taylor remainder, although K is rarely near
// singular (measured with sphVerify, n = 160: at most one row of 25,600 has an LU condition estimate above 1e4,
// yet the edge rows carry errors of O(1) and make the all-particle RMSE 0.21 (eps 0) and 5.4 (eps 0.2)). A row is
// therefore flagged when (a) the LU reciprocal condition estimate of K is below 1/conditionLimit, or (b) its
// asymmetry |K - K^T|_F exceeds asymmetryTolerance |K|_F (default 0.02; interior rows of a regular lattice have ~0).
// Flagged rows are solved on the symmetric form K = sum_j Ws_ij p_ij p_ij^T (T = p, Ws = V_j r.grad w / |r|^2 >= 0:
// weighted least squares, same exactness class; FULL_INVERSE2_ROBUST);
// if that is singular too, TaylorModel's isotropic fallback applies. Flagged and fallback rows are counted in the
// stencil statistics. conditionLimit = asymmetryTolerance = 1e300 reproduces the seed's model as published.
#pragma once
#include "sph/operators/TaylorModel.hpp"

#include <optional>

namespace sph {

template <int D, OperatorKind Kind>
class FullInverse2Model final : public TaylorModel<D, FullInverse2Model<D, Kind>, Kind> {
  using Base = TaylorModel<D, FullInverse2Model<D, Kind>, Kind>;

public:
  explicit FullInverse2Model(const ParameterSet& p)
      : params_(p), minRcond_(1.0 / p.at("conditionLimit")), asymTol_(p.at("asymmetryTolerance")),
        robust_(p.at("symmetricFallback") != 0) {}

  // Gamma for any selector matrix E (one column per output; TaylorModel's E, or a joint build's).
  template <class EM>
  bool coefficients(const typename Base::System& s, const EM& E, EM& G, TaylorForm& form, RowReport& rep) const {
    double rc = 0;
    const typename Base::MatM K = s.system(s.q, s.Wseed);
    const bool nearlySymmetric = (K - K.transpose()).norm() <= asymTol_ * K.norm();
    if (nearlySymmetric && solveTransposed<D>(K, E, G, minRcond_, rc)) {
      rep.condition = 1.0 / rc;
      return true;
    }
    rep.illConditioned = true;
    rep.condition = rc > 0 ? 1.0 / rc : 1e300;
    if (!robust_) return false;
    form = TaylorForm::Symmetric;
    return solveTransposed<D>(s.system(s.p, s.Wsymmetric), E, G, 1e-14, rc);
  }

  const ParameterSet& parameterValues() const { return params_; }

  // One local solve for this Laplacian and the gradient of the same system (FULL_INVERSE2_GRADIENT,
  // sph/operators/FullInverse2Targets.hpp), defined there.
  std::optional<std::pair<Stencil, Stencil>> buildWith(const Operator<D>& other, const ParticleCloud<D>& cloud,
                                                       const NeighbourList<D>& nl) const override;

  // The model's parameters, as its registry entries declare them.
  static std::vector<ParameterInfo> parameters() {
    return {
        {"conditionLimit", "condition estimate of K above which a row is ill-conditioned", 1e8, 1.0, 1e300},
        {"asymmetryTolerance", "flag a row when |K - K^T| > tolerance |K| (Frobenius; 1e300: never)", 0.02, 0.0, 1e300},
        {"symmetricFallback", "1: solve ill-conditioned rows on the symmetric form; 0: isotropic fallback", 1, 0, 1}};
  }

private:
  ParameterSet params_;
  double minRcond_, asymTol_;
  bool robust_;
};

} // namespace sph

// buildWith of FULL_INVERSE2 needs FullInverse2Targets, which needs this class: its definition is there.
#include "sph/operators/FullInverse2Targets.hpp"
