// UNCORRECTED_GRADIENT: the plain SPH difference gradient (Monaghan 1992).
//
//   <grad phi>_i = sum_j V_j (phi_j - phi_i) grad w_ij
// Exact for constants; exact for linear fields only on symmetric full-support lattices (sum V grad w (x) r = I),
// so it claims convergence on regular clouds only.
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
                                             sph::OperatorKind::Gradient, {"1"}, sph::Regime::Regular, 2.0, {}}));
}
