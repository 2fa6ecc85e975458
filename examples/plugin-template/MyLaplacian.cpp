// MY_LAPLACIAN — a complete out-of-tree Laplacian model: the NORMAL Laplacian, renormalised.
//
// NORMAL (Morris et al. 1997) is  <lap phi>_i = 2 sum_j F_j phi_ij  with the positive weight
//   F_j = V_j (r_ij . grad w_ij) / |r_ij|^2   (uncorrected kernel gradient, so F_j >= 0).
// It is consistent only if the discrete moment sum_j F_j |r_ij|^2 equals D, which a lattice at fixed h/dx does
// not satisfy; hence it never converges. This model measures that moment instead of assuming it, and removes
// the first-order Taylor term with the corrected gradient g_i (linear-exact, seed eqs. 1-2):
//
//   <lap phi>_i = 2 D sum_j F_j (phi_ij - r_ij . g_i)  /  sum_j F_j P_j ,     P_j = sum_d p_ij^dd,
//
// where p_ij^dd = (r_ij^d)^2 - r_ij . c^dd is the leakage-corrected square of TaylorSystem.hpp, so that
// phi_ij - r_ij . g_i = 1/2 p_ij . h holds exactly for every quadratic phi (h = [phi_xx, phi_yy, 2 phi_xy]).
// Derivation: assume an isotropic Hessian phi_xx = phi_yy (= phi_zz) = lambda, no mixed part; then
// phi_ij - r_ij . g_i = lambda P_j / 2; weight every neighbour by F_j and sum: lambda = 2 sum F (..) / sum F P,
// and <lap phi> = D lambda.
//   Exact for: constants and linear phi (phi_ij - r_ij . g_i = 0), and |r|^2 (lambda = 2): tokens 1, x, y, z, r2.
//   Not exact for x^2 alone or xy (the anisotropic part is not resolved): like SUM(2*), it is second order on
//   regular lattices (where sum F x^2 = sum F y^2 and sum F xy = 0 by symmetry) and plateaus under disorder.
//   As a stencil (what libsph stores): with s = sum_j F_j r_ij and g_i = sum_k V_k phi_ik g~w_ik,
//   <lap phi>_i = sum_k a_ik (phi_k - phi_i),   a_ik = (2 D / sum_j F_j P_j) (F_k - V_k g~w_ik . s).
// Parameter radialExponent s: F_j is multiplied by |r_ij|^-s (the length scale cancels in the ratio); any s keeps
// the exactness class, s = 0 is the plain NORMAL weight.
#include "sph/operators/TaylorSystem.hpp"
#include "sph/plugin/PluginApi.hpp"

#include <cmath>

namespace {

template <int D> class MyLaplacian final : public sph::LocalStencilModel<D, MyLaplacian<D>> {
public:
  static constexpr sph::OperatorKind kind = sph::OperatorKind::Laplacian;
  static constexpr bool addsIdentity = false; // weights act on phi_k - phi_i
  using Workspace = sph::TaylorSystem<D>;     // per-thread scratch: r_ij, V_j, g~w_ij, p_ij, Ws_ij = F_j

  explicit MyLaplacian(const sph::ParameterSet& p) : exponent_(p.at("radialExponent")) {}

  void row(sph::Index i, const sph::ParticleCloud<D>& cloud, const sph::NeighbourList<D>& nl, Workspace& s,
           sph::StencilRow& out, sph::RowReport& rep) const {
    if (nl.count(i) == 0) {
      rep.fallback = true; // isolated particle: all-zero row
      return;
    }
    if (!s.gather(i, cloud, nl)) rep.illConditioned = true; // singular moment matrix: L is a pseudo-inverse
    Eigen::VectorXd F = s.Wsymmetric;
    if (exponent_ != 0)
      for (sph::Index k = 0; k < s.n; ++k) F[k] *= std::pow(nl.r(nl.begin(i) + k), -exponent_);
    double moment = 0; // sum_j F_j P_j
    for (sph::Index k = 0; k < s.n; ++k) moment += F[k] * s.p.col(k).template head<D>().sum();
    if (!std::isfinite(moment) || !(std::abs(moment) > 1e-300)) {
      rep.fallback = true; // degenerate neighbourhood: leave the row zero rather than emit NaN
      return;
    }
    const sph::Vec<D> sum = s.r * F; // s = sum_j F_j r_ij
    const double scale = 2.0 * D / moment;
    for (sph::Index k = 0; k < s.n; ++k) out(0, k) = scale * (F[k] - s.V[k] * s.gt.col(k).dot(sum));
  }

private:
  double exponent_;
};

} // namespace

// The plugin ID (MyLaplacian) must match the first argument of sph_add_plugin(); the registry key is the model name.
SPH_PLUGIN(MyLaplacian)
void sph_register_MyLaplacian(sph::Registry& r) {
  r.add(sph::makeEntry<MyLaplacian>(
      {"MY_LAPLACIAN",
       "NORMAL Laplacian renormalised by its measured moment, gradient-corrected; exact for linear and |r|^2",
       sph::OperatorKind::Laplacian,
       {"1", "x", "y", "z", "r2"},
       sph::Regime::Regular,
       1.8,
       {{"radialExponent", "extra weight |r_ij|^-s on the NORMAL weight (s = 0: plain NORMAL weight)", 0.0, -2.0, 2.0}}}));
}
