// Step module "bodyForce", in scenes with a body force g: the predictor's term u*_i += dt g (fluid rows).
#include "sph/solver/StepModule.hpp"

namespace sph {

template <int D> class BodyForce : public StepModule<D> {
public:
  static std::unique_ptr<StepModule<D>> create(const StepScene<D>& scene) {
    return scene.settings.bodyForce.squaredNorm() > 0 ? std::make_unique<BodyForce>() : nullptr;
  }
  std::string describe() const override { return "bodyForce"; }
  void run(StepState<D>& st) override {
    auto& us = st.predictedVelocity();
    const auto& fluid = st.solver.fluid;
    for (Index i = 0; i < st.n; ++i)
      if (fluid[size_t(i)]) us.row(i) += st.dt * st.settings.bodyForce.transpose();
  }
};

SPH_STEP_MODULE(BodyForce, "bodyForce", 450, "the predictor's body force u* += dt g (scenes with g != 0)");

} // namespace sph
