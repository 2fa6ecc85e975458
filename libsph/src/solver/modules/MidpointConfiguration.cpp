// Step module "midpoint", with timeScheme: midpoint: the step's operators are built where the particles are at the
// time the projected velocity belongs to, not at the start of the step.
//
// The theta projection (PressureProjection.cpp) makes w = (1 - theta) u^n + theta u^n+1 divergence-free and moves
// the particles with it, x^n+1 = x^n + dt w. With the operators built at x^n (timeScheme: euler) the divergence,
// the pressure gradient and the viscous term all belong to the start of the step while w belongs to its middle,
// an O(dt) lag in the constraint, so the scheme is first order in dt whatever theta is (the Taylor-Green error
// halves with dt at theta = 1, 0.6 and 0.5: docs/results/firstOrderSuspects.md). This module moves the fluid to
//     x* = x^n + (1 - theta) dt u^n
// before the neighbour search (at 100), so the neighbour list, the stencils, the wall ties and the PPE are those of
// x*; the projection then moves the particles the rest of the way, x^n+1 = x* + theta dt u^n+1. With theta = 1/2
// x* is the midpoint of the step and the constraint, (u^n + u^n+1) / 2 divergence-free at x^n+1/2, is centred:
// the implicit midpoint rule for the positions, second order in dt. theta = 1 would put x* at x^n (the euler
// scheme), so midpoint is refused with it.
//
// With theta = 1/2 the divergence left in u^n is not damped (the projection only reflects it, div u^n+1 =
// -div u^n), so the run's first step makes u^1 itself divergence-free (theta = 1, operators at x^0): the initial
// field of a case need not be discretely divergence-free.
#include "sph/solver/StepModule.hpp"

namespace sph {

SPH_PARAMETERS(kSolverSection,
               ParameterGroup("", "time scheme", 490)
                   .choice("timeScheme", "euler", {"euler", "midpoint"},
                           "euler: the step's operators at the particles' start positions (first order in dt); "
                           "midpoint: at x^n + (1 - projectionTheta) dt u^n, where the velocity the particles move "
                           "with belongs (second order in dt with projectionTheta 0.5; needs projectionTheta < 1)"));

namespace {
// midpoint with theta = 1 would be the euler scheme under another name
std::optional<UserError> midpointProblem(const ParameterValues& p) {
  if (p.choice("timeScheme") != "midpoint" || p.number("projectionTheta") < 1.0) return std::nullopt;
  return UserError(p.location("timeScheme"), "midpoint needs projectionTheta < 1 (with 1 the midpoint is the start of the step)",
                   "set projectionTheta: 0.5 for second order in dt, or timeScheme: euler");
}
} // namespace
SPH_PARAMETER_RULE(kSolverSection, midpointProblem);

template <int D> class MidpointConfiguration : public StepModule<D> {
public:
  explicit MidpointConfiguration(double theta) : theta_(theta) {}
  static std::unique_ptr<StepModule<D>> create(const StepScene<D>& scene) {
    const ParameterValues& p = scene.settings.parameters;
    if (p.choice("timeScheme") != "midpoint") return nullptr;
    if (auto e = midpointProblem(p)) throw *e;
    return std::make_unique<MidpointConfiguration>(p.number("projectionTheta"));
  }
  std::string describe() const override { return "midpoint(x^n + " + formatNumber(1 - theta_) + " dt u^n)"; }
  void run(StepState<D>& st) override {
    if (st.stepsBefore == 0) { // the first step projects u^1 itself, at x^0
      st.fullProjection = true;
      return;
    }
    const double c = 1 - theta_;
    st.moved = c;
    auto& X = st.cloud;
    const auto& u = X.vector("velocity");
    const auto& fluid = st.solver.fluid;
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < st.n; ++i)
      if (fluid[size_t(i)]) X.position.row(i) += (c * st.dt) * u.row(i);
  }

private:
  double theta_;
};

SPH_STEP_MODULE(MidpointConfiguration, "midpoint", 50,
                "timeScheme midpoint: the fluid moved to x^n + (1 - theta) dt u^n before the operators are built");

} // namespace sph
