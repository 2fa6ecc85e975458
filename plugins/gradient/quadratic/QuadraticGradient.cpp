// QUADRATIC_GRADIENT: a gradient exact for every quadratic field, by weighted least squares over the full
// second-order Taylor basis (the first-derivative rows of a GMLS / MLS order-2 fit; cf. the seed's FULL_INVERSE(2),
// Asai et al., CMAME 415:116203, 2023, whose Taylor expansion to second order this shares).
//
//   phi_j - phi_i ~ d_j . g_i + 1/2 d_j^T H_i d_j,   d_j = r_j - r_i
//   unknowns c = [h g, h^2 H_xx, h^2 H_yy, h^2 H_xy (, zz, yz, zx)]   (m = 5 in 2D, 9 in 3D),
//   basis    P_j = [d/h, d_x^2/(2h^2), d_y^2/(2h^2), d_x d_y/h^2, ...],
//   M_i = sum_j V_j w_ij P_j P_j^T,  c = M_i^-1 sum_j V_j w_ij P_j (phi_j - phi_i),
//   so  a_d(i,j) = V_j w_ij (M_i^-1 P_j)_d / h.
// CORRECTED_GRADIENT is exact for linear fields only, so on a disordered cloud its error is O(h) phi''; here the
// curvature is fitted rather than left in the remainder, and the error is O(h^2) on any cloud with at least m
// neighbours in general position. Measured by the generic convergence test (sin pi x sin pi y on [0,2]^2,
// h = 1.3 dx, interior RMSE of d/dx at n = 40 / 80 / 160): eps = 0: 1.62e-2 / 4.03e-3 / 1.02e-3, rate 1.98;
// eps = 0.2: 1.67e-2 / 4.16e-3 / 1.05e-3, rate 1.98 (seeds 1-3). Claimed order 1.9.
//
// Ill-conditioned rows (fewer than m neighbours, or all of them on a conic: a cloud edge, a near-collinear
// set) have a nearly singular M. When its reciprocal condition estimate is below 1/conditionLimit the row falls
// back to the corrected gradient (linear-exact) and is counted as a fallback row.
#include "sph/operators/CorrectionMatrix.hpp"
#include "sph/operators/LocalStencilModel.hpp"
#include "sph/operators/TaylorFit.hpp"
#include "sph/plugin/PluginApi.hpp"

namespace {

template <int D> class QuadraticGradient final : public sph::LocalStencilModel<D, QuadraticGradient<D>> {
  using Fit = sph::TaylorFit<D, 2>;

public:
  static constexpr sph::OperatorKind kind = sph::OperatorKind::Gradient;
  static constexpr bool addsIdentity = false;
  using Workspace = Fit;
  explicit QuadraticGradient(const sph::ParameterSet& p) : minRcond_(1.0 / p.at("conditionLimit")) {}

  void row(sph::Index i, const sph::ParticleCloud<D>& c, const sph::NeighbourList<D>& nl, Workspace& fit,
           sph::StencilRow& out, sph::RowReport& rep) const {
    fit.fit(i, c, nl);
    const double rcond = fit.invert();
    rep.condition = rcond > 0 ? 1.0 / rcond : 1e300;
    if (!(rcond >= minRcond_)) {
      rep.illConditioned = rep.fallback = true;
      double rc = 0;
      sph::correctedGradientRow<D>(i, c, nl, out, rc);
      return;
    }
    // only the first D rows of M^-1 are needed
    fit.write(Eigen::Matrix<double, D, Fit::size>(fit.inverse().template topRows<D>()), 1.0 / nl.h, out);
  }

private:
  double minRcond_;
};

} // namespace

SPH_PLUGIN(QuadraticGradient)
void sph_register_QuadraticGradient(sph::Registry& r) {
  r.add(sph::makeEntry<QuadraticGradient>(
      {"QUADRATIC_GRADIENT", "gradient from a weighted least-squares fit of the full quadratic Taylor basis, quadratic-exact",
       sph::OperatorKind::Gradient, {"1", "x", "y", "z", "x2", "y2", "z2", "xy", "yz", "zx", "r2"}, sph::Regime::Disordered,
       1.9, {{"conditionLimit", "condition estimate of the fit matrix above which a row falls back to CORRECTED_GRADIENT", 1e10, 1.0, 1e300}}}));
}
