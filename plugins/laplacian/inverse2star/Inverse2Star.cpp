// INVERSE2STAR — INVERSE(2*): the Taylor system without the mixed derivative, solved exactly.
//
// Unknowns h_B = [phi_xx, phi_yy(, phi_zz)], test vectors q_B, p_B restricted to the pure squares:
//   K_BB h_B = b_B,  (K_BB)_ab = sum_j W~_ij q^a_ij p^b_ij,  <lap phi>_i = (1..1) K_BB^-1 b_B.
// Exact for linear phi and for x^2, y^2 (z^2) on any cloud; a mixed term xy leaks into b_B through the ignored
// K_B,xy column, so it is not exact for xy, and it plateaus under disorder.
#include "sph/operators/TaylorModel.hpp"
#include "sph/plugin/PluginApi.hpp"

namespace {

template <int D> class Inverse2Star final : public sph::TaylorModel<D, Inverse2Star<D>> {
  using Base = sph::TaylorModel<D, Inverse2Star<D>>;

public:
  explicit Inverse2Star(const sph::ParameterSet&) {}
  bool coefficients(const typename Base::System& s, const typename Base::EMat& E, typename Base::EMat& G,
                    sph::TaylorForm&, sph::RowReport& rep) const {
    const sph::Mat<D> Kbb = s.system(s.q, s.Wseed).template topLeftCorner<D, D>();
    const sph::Mat<D> Kt = Kbb.transpose();
    const sph::Mat<D> inverse = sph::smallInverse(Kt);
    const double rc = sph::reciprocalCondition(Kt, inverse);
    rep.condition = rc > 0 ? 1.0 / rc : 1e300;
    if (!(rc > 1e-12)) return false;
    G.setZero();
    for (int c = 0; c < int(E.cols()); ++c) G.col(c).template head<D>() = inverse * sph::Vec<D>(E.col(c).template head<D>());
    return G.allFinite();
  }
};

} // namespace

SPH_PLUGIN(Inverse2Star)
void sph_register_Inverse2Star(sph::Registry& r) {
  r.add(sph::makeEntry<Inverse2Star>({"INVERSE2STAR", "INVERSE(2*): Taylor system without the mixed term, solved exactly",
                                      sph::OperatorKind::Laplacian, {"1", "x", "y", "z", "x2", "y2", "z2", "r2"},
                                      sph::Regime::Regular, 1.8, {}}));
}
