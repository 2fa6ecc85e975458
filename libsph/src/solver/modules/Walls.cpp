// Step module "walls", in scenes with wall particles: the MLS weights of the fluid at every wall particle's mirror
// point m = 2 b - x (fixed, see IsphSolver::useOrder), and the velocity extension of each wall's boundary-condition
// model from the velocity interpolated there (sph/boundary/BoundaryCondition.hpp). Later modules extend u* and the
// final u with the same weights (StepState::extendToWalls).
#include "sph/solver/StepModule.hpp"

namespace sph {

template <int D> class WallTies : public StepModule<D> {
public:
  explicit WallTies(std::string models) : models_(std::move(models)) {}
  static std::unique_ptr<StepModule<D>> create(const StepScene<D>& scene) {
    if (!scene.walls) return nullptr;
    std::string m;
    for (const auto& name : scene.wallModels) m += (m.empty() ? "" : ", ") + name;
    return std::make_unique<WallTies>(m);
  }
  std::string describe() const override { return "walls(mirror ties in PPE; " + models_ + ")"; }
  void run(StepState<D>& st) override {
    auto& sv = st.solver;
    st.ties = buildPointInterpolation<D>(st.cloud, st.settings.domain, sv.fluid, sv.mirror, st.settings.kernel, st.h,
                                         st.settings.wallInterpolationOrder);
    st.extendToWalls = [&st, mirrorVelocity = std::vector<Vec<D>>(sv.walls.size()), modelIn = std::vector<Vec<D>>(),
                        modelOut = std::vector<Vec<D>>()](typename ParticleCloud<D>::VectorField& v) mutable {
      const auto& sv = st.solver;
      const auto& ties = st.ties;
#pragma omp parallel for schedule(static)
      for (size_t k = 0; k < sv.walls.size(); ++k) {
        Vec<D> vm = Vec<D>::Zero();
        for (Index q = ties.offset[k]; q < ties.offset[k + 1]; ++q) vm += ties.weight[size_t(q)] * v.row(ties.source[size_t(q)]).transpose();
        mirrorVelocity[k] = vm;
      }
      for (size_t j = 0; j < st.boundaries.models.size(); ++j) {
        const auto& wp = sv.wallPoints[j];
        const auto& slots = sv.wallSlots[j];
        modelIn.resize(wp.size());
        modelOut.resize(wp.size());
        for (size_t k = 0; k < wp.size(); ++k) modelIn[k] = mirrorVelocity[slots[k]];
        st.boundaries.models[j]->extendVelocity(wp, modelIn, modelOut);
        for (size_t k = 0; k < wp.size(); ++k) v.row(wp.particle[k]) = modelOut[k].transpose();
      }
    };
    st.extendToWalls(st.cloud.vector("velocity"));
  }

private:
  std::string models_;
};

SPH_STEP_MODULE(WallTies, "walls", 300);

} // namespace sph
