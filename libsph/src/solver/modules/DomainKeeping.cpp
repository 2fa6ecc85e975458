// Step module "domain", always: keep fluid particles in the domain box. Periodic directions wrap; a particle that
// crossed a wall face of the box (the mirror ties give no repulsion, so this can happen near the lid corners) is
// reflected back inside, its normal velocity set to the wall's, and the event counted. Then the wall particles
// take their boundary-condition values of the final velocity (for output and probes).
#include "sph/solver/StepModule.hpp"

namespace sph {

template <int D> class DomainKeeping : public StepModule<D> {
public:
  static std::unique_ptr<StepModule<D>> create(const StepScene<D>&) { return std::make_unique<DomainKeeping>(); }
  std::string describe() const override { return "domain"; }
  void run(StepState<D>& st) override {
    const auto& s_ = st.settings;
    auto& X = st.cloud;
    const Index n = st.n;
    const auto& fluid = st.solver.fluid;
    auto& u = X.vector("velocity");
    auto& info = st.info;
  Index reflections = 0;
  for (int d = 0; d < D; ++d) {
    const double lo = s_.domain.lo[d], hi = s_.domain.hi[d], L = hi - lo;
#pragma omp parallel for schedule(static) reduction(+ : reflections)
    for (Index i = 0; i < n; ++i) {
      if (!fluid[size_t(i)]) continue;
      double& x = X.position(i, d);
      if (s_.domain.periodic[d]) {
        if (x < lo) x += L;
        else if (x >= hi) x -= L;
      } else if (x < lo || x > hi) {
        x = x < lo ? std::min(2 * lo - x, lo + 0.5 * s_.dx) : std::max(2 * hi - x, hi - 0.5 * s_.dx);
        u(i, d) = 0.0;
        ++reflections;
      }
    }
  }
  info.wallReflections = reflections;
    st.extendToWalls(u);
  }
};

SPH_STEP_MODULE(DomainKeeping, "domain", 700);

} // namespace sph
