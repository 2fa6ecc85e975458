// Step module "neighbours": the neighbour list of the fluid rows (a wall row of the PPE is a mirror tie, and no
// operator is applied at a wall particle), from a Verlet list kept across steps (sph/neighbours/VerletList.hpp):
// a new search only when a particle has moved half the skin since the last one, or the particle order was
// renewed. The list is the one a search at every step gives, bit for bit. It pays only where particles move much
// less than the skin per step: with shifting a particle moves up to cfl h + maxShift dx per step.
#include "sph/solver/StepModule.hpp"

namespace sph {

SPH_PARAMETERS(kSolverSection,
               ParameterGroup("", "neighbour list", 100)
                   .number("neighbourSkin", 0.0,
                           "Verlet skin in units of h: pairs within the support radius plus the skin are kept, and "
                           "searched again when a particle has moved half the skin (0: a search every step; in the "
                           "shifted cavity no skin pays, docs/results/verletList.md)",
                           ParameterRange().atLeast(0).atMost(2)));

template <int D> class NeighbourUpdate : public StepModule<D> {
public:
  static std::unique_ptr<StepModule<D>> create(const StepScene<D>& scene) {
    return std::make_unique<NeighbourUpdate>(scene.settings.parameters.number("neighbourSkin"));
  }
  explicit NeighbourUpdate(double skin) : skin_(skin) {}
  std::string describe() const override {
    return skin_ > 0 ? "neighbours(Verlet list, skin " + formatNumber(skin_) + " h)" : "neighbours(search every step)";
  }
  void run(StepState<D>& st) override {
    const auto& s = st.settings;
    auto& sv = st.solver;
    if (!sv.neighbourCandidates || sv.neighbourCandidates->skin() != skin_) sv.neighbourCandidates = std::make_unique<VerletList<D>>(skin_);
    const long searches = sv.neighbourCandidates->searches();
    st.neighbours = sv.neighbourCandidates->update(st.cloud, s.domain, {s.kernel, st.h, s.backend, &sv.searchedRows(), sv.lastPairCount});
    st.info.neighbourSearch = sv.neighbourCandidates->searches() > searches;
    sv.lastPairCount = st.neighbours.pairCount();
    st.info.neighbourCount.resize(size_t(st.n));
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < st.n; ++i) st.info.neighbourCount[size_t(sv.order[size_t(i)])] = int(st.neighbours.count(i));
  }

private:
  double skin_;
};

SPH_STEP_MODULE(NeighbourUpdate, "neighbours", 100, "the neighbour list of the step");

} // namespace sph
