// The step-module table (see sph/solver/StepModule.hpp). Modules register themselves from their own files; libsph
// is a shared library, so their static registrations run when it is loaded.
#include "sph/solver/StepModule.hpp"

#include <algorithm>

namespace sph {

namespace {
template <int D> std::vector<StepModuleEntry<D>>& table() {
  static std::vector<StepModuleEntry<D>> t;
  return t;
}
} // namespace

template <int D> const std::vector<StepModuleEntry<D>>& stepModules() { return table<D>(); }

template <int D> void addStepModule(StepModuleEntry<D> entry) {
  auto& t = table<D>();
  SPH_CHECK(std::none_of(t.begin(), t.end(), [&](const auto& e) { return e.position == entry.position; }),
            "two step modules at position " << entry.position);
  t.push_back(std::move(entry));
  std::stable_sort(t.begin(), t.end(), [](const auto& a, const auto& b) { return a.position < b.position; });
}

template <int D> void StepState<D>::split(const std::string& name) {
  const auto now = std::chrono::steady_clock::now();
  info.timings.add(name, std::chrono::duration<double>(now - mark).count());
  mark = now;
}

template const std::vector<StepModuleEntry<2>>& stepModules<2>();
template const std::vector<StepModuleEntry<3>>& stepModules<3>();
template void addStepModule<2>(StepModuleEntry<2>);
template void addStepModule<3>(StepModuleEntry<3>);
template struct StepState<2>;
template struct StepState<3>;

} // namespace sph
