// FULL_INVERSE2 and FULL_INVERSE2_HESSIAN: the seed's second-order Taylor-consistent model (Fujioka, Tsuji & Asai;
// Asai et al., CMAME 415:116203, 2023, eqs. 3-6). The model and its treatment of ill-conditioned rows are in
// sph/operators/FullInverse2Model.hpp, which the models that fall back to it share. FULL_INVERSE2_GRADIENT: the
// quadratic-exact gradient of the same system; FULL_INVERSE2 built with it is one local solve
// (sph/operators/FullInverse2Targets.hpp).
#include "sph/operators/FullInverse2Model.hpp"
#include "sph/plugin/PluginApi.hpp"

namespace {
template <int D> using FullInverse2Laplacian = sph::FullInverse2Model<D, sph::OperatorKind::Laplacian>;
template <int D> using FullInverse2Hessian = sph::FullInverse2Model<D, sph::OperatorKind::Hessian>;
template <int D> using FullInverse2Gradient = sph::FullInverse2Targets<D, false>;
} // namespace

SPH_PLUGIN(FullInverse2)
void sph_register_FullInverse2(sph::Registry& r) {
  const std::vector<std::string> all{"1", "x", "y", "z", "x2", "y2", "z2", "xy", "yz", "zx", "r2"};
  const auto params = FullInverse2Laplacian<2>::parameters();
  r.add(sph::makeEntry<FullInverse2Laplacian>({"FULL_INVERSE2", "Taylor-consistent to 2nd order, full K^-1 (seed eqs. 3-6)",
                                               sph::OperatorKind::Laplacian, all, sph::Regime::Disordered, 0.9, params}));
  r.add(sph::makeEntry<FullInverse2Hessian>({"FULL_INVERSE2_HESSIAN", "every second derivative from the full K^-1 system",
                                             sph::OperatorKind::Hessian, all, sph::Regime::Disordered, 0.9, params}));
  r.add(sph::makeEntry<FullInverse2Gradient>({"FULL_INVERSE2_GRADIENT",
                                              "quadratic-exact gradient from the FULL_INVERSE2 system (one local solve with FULL_INVERSE2)",
                                              sph::OperatorKind::Gradient, all, sph::Regime::Disordered, 1.8, params}));
}
