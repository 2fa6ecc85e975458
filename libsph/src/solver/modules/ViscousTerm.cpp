// Step module "viscosity", in scenes with nu > 0: the predictor's viscous term u*_i += dt nu lap u_i (fluid rows),
// with the viscous Laplacian stencil.
#include "sph/solver/StepModule.hpp"

namespace sph {

template <int D> class ViscousTerm : public StepModule<D> {
public:
  explicit ViscousTerm(std::string model) : model_(std::move(model)) {}
  static std::unique_ptr<StepModule<D>> create(const StepScene<D>& scene) {
    return scene.settings.viscosity > 0 ? std::make_unique<ViscousTerm>(scene.settings.viscousLaplacian) : nullptr;
  }
  std::string describe() const override { return "viscosity(" + model_ + ")"; }
  void run(StepState<D>& st) override {
    const auto& u = st.cloud.vector("velocity");
    auto& us = st.predictedVelocity();
    const auto& fluid = st.solver.fluid;
    const double nu = st.settings.viscosity, dt = st.dt;
    for (int d = 0; d < D; ++d) {
      const Eigen::VectorXd l = st.viscousLaplacian->apply(0, u.col(d));
#pragma omp parallel for schedule(static)
      for (Index i = 0; i < st.n; ++i)
        if (fluid[size_t(i)]) us(i, d) += dt * nu * l[i];
    }
  }

private:
  std::string model_;
};

SPH_STEP_MODULE(ViscousTerm, "viscosity", 400, "the predictor's viscous term u* += dt nu lap u (scenes with nu > 0)");

} // namespace sph
