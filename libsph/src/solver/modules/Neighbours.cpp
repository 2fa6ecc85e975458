// Step module "neighbours": the neighbour list of the fluid rows (a wall row of the PPE is a mirror tie, and no
// operator is applied at a wall particle), sized from the last step's pair count.
#include "sph/solver/StepModule.hpp"

namespace sph {

template <int D> class NeighbourUpdate : public StepModule<D> {
public:
  static std::unique_ptr<StepModule<D>> create(const StepScene<D>&) { return std::make_unique<NeighbourUpdate>(); }
  std::string describe() const override { return "neighbours"; }
  void run(StepState<D>& st) override {
    const auto& s = st.settings;
    auto& sv = st.solver;
    st.neighbours = buildNeighbourList<D>(st.cloud, s.domain, {s.kernel, st.h, s.backend, &sv.fluid, sv.lastPairCount});
    sv.lastPairCount = st.neighbours.pairCount();
    st.info.neighbourCount.resize(size_t(st.n));
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < st.n; ++i) st.info.neighbourCount[size_t(sv.order[size_t(i)])] = int(st.neighbours.count(i));
  }
};

SPH_STEP_MODULE(NeighbourUpdate, "neighbours", 100, "the neighbour list of the step");

} // namespace sph
