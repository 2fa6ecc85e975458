// Step module "stencils": the PPE Laplacian, the viscous Laplacian (the same stencil when the models agree) and the
// gradient of the chosen models, on this step's neighbour list; the PPE Laplacian and the gradient from one local
// solve when their models share a Taylor system (Operator::buildWith: FULL_INVERSE2 with FULL_INVERSE2_GRADIENT).
#include "sph/solver/StepModule.hpp"

namespace sph {

template <int D> class StencilBuild : public StepModule<D> {
public:
  explicit StencilBuild(const StepScene<D>& scene) : scene_(scene.settings.ppeLaplacian + ", " + scene.settings.gradient) {}
  static std::unique_ptr<StepModule<D>> create(const StepScene<D>& scene) { return std::make_unique<StencilBuild>(scene); }
  std::string describe() const override { return "stencils(" + scene_ + ")"; }
  void run(StepState<D>& st) override {
    auto& sv = st.solver;
    if (auto both = sv.ppeLaplacian->buildWith(*sv.gradient, st.cloud, st.neighbours)) { // one local solve for both
      st.ppeLaplacian = std::move(both->first);
      st.gradient = std::move(both->second);
    } else {
      st.ppeLaplacian = sv.ppeLaplacian->build(st.cloud, st.neighbours);
      st.gradient = sv.gradient->build(st.cloud, st.neighbours);
    }
    if (!sv.sameLaplacian) st.ownViscousLaplacian = sv.viscousLaplacian->build(st.cloud, st.neighbours);
    st.viscousLaplacian = sv.sameLaplacian ? &st.ppeLaplacian : &st.ownViscousLaplacian;
    st.info.illConditionedRows = Index(st.sumOverRanks(double(st.ppeLaplacian.stats.illConditioned))); // own rows only
    if (!st.ppeLaplacian.rowModel.empty()) { // which way of a composite PPE Laplacian built each row; -1: no row (walls)
      auto& m = st.cloud.scalar(kLaplacianModelField);
      for (Index i = 0; i < st.cloud.size(); ++i)
        m[i] = st.neighbours.searched(i) ? double(st.ppeLaplacian.rowModel[size_t(i)]) : -1.0;
    }
  }

private:
  std::string scene_;
};

SPH_STEP_MODULE(StencilBuild, "stencils", 200, "the stencils of the PPE Laplacian, viscous Laplacian and gradient models");

} // namespace sph
