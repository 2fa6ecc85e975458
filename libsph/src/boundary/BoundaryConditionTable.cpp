// The boundary-condition table (see sph/boundary/BoundaryConditionTable.hpp). Models register themselves from
// their own files (SPH_BOUNDARY_CONDITION); libsph is a shared library, so their static registrations run when it
// is loaded.
#include "sph/boundary/BoundaryConditionTable.hpp"
#include "sph/core/Error.hpp"

#include <algorithm>

namespace sph {

namespace {
std::vector<BoundaryConditionEntry>& table() {
  static std::vector<BoundaryConditionEntry> t;
  return t;
}
} // namespace

void addBoundaryCondition(BoundaryConditionEntry entry) {
  SPH_CHECK(!findBoundaryCondition(entry.info.name), "boundary condition '" << entry.info.name << "' registered twice");
  auto& t = table();
  t.push_back(std::move(entry));
  std::sort(t.begin(), t.end(), [](const auto& a, const auto& b) { return a.info.name < b.info.name; });
}

const std::vector<BoundaryConditionEntry>& boundaryConditions() { return table(); }

const BoundaryConditionEntry* findBoundaryCondition(const std::string& name) {
  for (const auto& e : table())
    if (e.info.name == name) return &e;
  return nullptr;
}

std::vector<std::string> markerTypeNames() {
  std::vector<std::string> n{"fluid"};
  for (const auto& e : table()) n.push_back(e.info.name);
  return n;
}

template <int D> std::unique_ptr<BoundaryCondition<D>> makeBoundaryCondition(const std::string& name, const BoundaryValues& values) {
  const BoundaryConditionEntry* e = findBoundaryCondition(name);
  if (!e) throw InternalError("no boundary condition '" + name + "' (the case loader checks marker types)");
  if constexpr (D == 2) return e->make2(values);
  else return e->make3(values);
}

template std::unique_ptr<BoundaryCondition<2>> makeBoundaryCondition<2>(const std::string&, const BoundaryValues&);
template std::unique_ptr<BoundaryCondition<3>> makeBoundaryCondition<3>(const std::string&, const BoundaryValues&);

} // namespace sph
