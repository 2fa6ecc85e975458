// NORMAL: the usual SPH Laplacian (Brookshaw 1985; Morris et al. 1997), with the uncorrected kernel gradient.
//
//   <lap phi>_i = 2 sum_j V_j (phi_j - phi_i) (r_ij . grad w_ij) / |r_ij|^2
// Exact for constants only; its consistency relies on a full, regular support (sum V (r.grad w) x^2/|r|^2 -> 1),
// which the discrete lattice satisfies only up to an O(1) error in (dx/h): it does not converge as dx -> 0 at
// fixed h/dx, regular or disordered (the seed's Fig. 1). It declares no convergence regime.
#include "sph/operators/LocalStencilModel.hpp"
#include "sph/plugin/PluginApi.hpp"

namespace {

template <int D> class Normal final : public sph::LocalStencilModel<D, Normal<D>> {
public:
  static constexpr sph::OperatorKind kind = sph::OperatorKind::Laplacian;
  static constexpr bool addsIdentity = false;
  struct Workspace {};
  explicit Normal(const sph::ParameterSet&) {}

  void row(sph::Index i, const sph::ParticleCloud<D>& c, const sph::NeighbourList<D>& nl, Workspace&,
           sph::StencilRow& out, sph::RowReport&) const {
    for (sph::Index k = 0; k < out.size(); ++k) {
      const sph::Index p = nl.begin(i) + k;
      const double r2 = nl.r(p) * nl.r(p);
      out(0, k) = 2.0 * c.volume[nl.neighbour[size_t(p)]] * nl.rij.col(p).dot(nl.gradW(p)) / r2;
    }
  }
};

} // namespace

SPH_PLUGIN(Normal)
void sph_register_Normal(sph::Registry& r) {
  r.add(sph::makeEntry<Normal>({"NORMAL", "usual SPH Laplacian 2 sum V phi_ij r.grad w / r^2 (Morris et al. 1997)",
                                sph::OperatorKind::Laplacian, {"1"}, sph::Regime::None, 0.0, {}}));
}
