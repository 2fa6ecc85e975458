// UNCORRECTED_GRADIENT: the plain SPH difference gradient (Monaghan 1992).
//
//   <grad phi>_i = sum_j V_j (phi_j - phi_i) grad w_ij
// Exact for constants only. Even on a regular lattice its moment sum_j V_j grad w_ij (x) r_ij is not I at a
// fixed h/dx (Wendland C2, h = 1.3 dx: a relative error of ~1.3 % that does not shrink with dx; the generic
// convergence test measured interior RMSE 0.058 / 0.045 / 0.042 at n = 40 / 80 / 160, rate 0.09), so it claims
// no convergence regime.
#include "sph/operators/LocalStencilModel.hpp"
#include "sph/plugin/PluginApi.hpp"

namespace {

template <int D> class UncorrectedGradient final : public sph::LocalStencilModel<D, UncorrectedGradient<D>> {
public:
  static constexpr sph::OperatorKind kind = sph::OperatorKind::Gradient;
  static constexpr bool addsIdentity = false;
  struct Workspace {};
  explicit UncorrectedGradient(const sph::ParameterSet&) {}

  void row(sph::Index i, const sph::ParticleCloud<D>& c, const sph::NeighbourList<D>& nl, Workspace&,
           sph::StencilRow& out, sph::RowReport&) const {
    for (sph::Index k = 0; k < out.size(); ++k) {
      const sph::Index p = nl.begin(i) + k;
      const double Vj = c.volume[nl.neighbour[size_t(p)]];
      const sph::Vec<D> g = nl.gradW(p);
      for (int d = 0; d < D; ++d) out(d, k) = Vj * g[d];
    }
  }
};

} // namespace

SPH_PLUGIN(UncorrectedGradient)
void sph_register_UncorrectedGradient(sph::Registry& r) {
  r.add(sph::makeEntry<UncorrectedGradient>({"UNCORRECTED_GRADIENT", "plain SPH gradient sum_j V_j phi_ij grad w_ij",
                                             sph::OperatorKind::Gradient, {"1"}, sph::Regime::None, 0.0, {}}));
}
