// CORRECTED_GRADIENT: the kernel-gradient-corrected SPH gradient (seed eqs. 1-2; Bonet & Lok 1999).
//
//   <grad phi>_i = sum_j V_j (phi_j - phi_i) L_i grad w_ij,   L_i = [sum_j V_j grad w_ij (x) r_ij]^-1
// Exact for every linear field on any cloud with a non-degenerate neighbourhood. The divergence of a vector
// field is the trace of this stencil applied per component (sph::divergence in sph/operators/Stencil.hpp). Rows with a singular moment
// matrix use its pseudo-inverse and are counted as ill-conditioned.
#include "sph/operators/CorrectionMatrix.hpp"
#include "sph/operators/LocalStencilModel.hpp"
#include "sph/plugin/PluginApi.hpp"

namespace {

template <int D> class CorrectedGradient final : public sph::LocalStencilModel<D, CorrectedGradient<D>> {
public:
  static constexpr sph::OperatorKind kind = sph::OperatorKind::Gradient;
  static constexpr bool addsIdentity = false;
  struct Workspace {};
  explicit CorrectedGradient(const sph::ParameterSet&) {}

  void row(sph::Index i, const sph::ParticleCloud<D>& c, const sph::NeighbourList<D>& nl, Workspace&,
           sph::StencilRow& out, sph::RowReport& rep) const {
    double rcond = 0;
    rep.illConditioned = !sph::correctedGradientRow<D>(i, c, nl, out, rcond);
    rep.condition = rcond > 0 ? 1.0 / rcond : 1e300;
  }
};

} // namespace

SPH_PLUGIN(CorrectedGradient)
void sph_register_CorrectedGradient(sph::Registry& r) {
  r.add(sph::makeEntry<CorrectedGradient>({"CORRECTED_GRADIENT", "kernel-gradient corrected gradient, linear-exact (seed eqs. 1-2)",
                                           sph::OperatorKind::Gradient, {"1", "x", "y", "z"}, sph::Regime::Disordered,
                                           1.0, {}}));
}
