// The step-module table (see sph/solver/StepModule.hpp). Modules register themselves from their own files; libsph
// is a shared library, so their static registrations run when it is loaded.
#include "sph/solver/StepModule.hpp"

#include <algorithm>

namespace sph {

namespace {
SelectionTable<StepModuleFactories>& table() {
  static SelectionTable<StepModuleFactories> t("step module");
  return t;
}
const bool listed = (table(), true); // in the catalogue from the start (sph/core/Selection.hpp)
} // namespace

void addStepModule(Selectable info, StepModuleFactories factories) {
  for (const auto& e : table().entries())
    SPH_CHECK(e.payload.position != factories.position, "two step modules at position " << factories.position);
  table().add(std::move(info), std::move(factories));
}

template <int D> std::vector<StepModuleEntry<D>> stepModules() {
  std::vector<StepModuleEntry<D>> v;
  for (const auto& e : table().entries()) {
    if constexpr (D == 2) v.push_back({e.info.name, e.payload.position, e.payload.make2});
    else v.push_back({e.info.name, e.payload.position, e.payload.make3});
  }
  std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.position < b.position; });
  return v;
}

template <int D> void StepState<D>::split(const std::string& name) {
  const auto now = std::chrono::steady_clock::now();
  info.timings.add(name, std::chrono::duration<double>(now - mark).count());
  mark = now;
}

template std::vector<StepModuleEntry<2>> stepModules<2>();
template std::vector<StepModuleEntry<3>> stepModules<3>();
template struct StepState<2>;
template struct StepState<3>;

} // namespace sph
