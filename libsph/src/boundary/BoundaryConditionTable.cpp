// The boundary-condition table (see sph/boundary/BoundaryConditionTable.hpp). Models register themselves from
// their own files (SPH_BOUNDARY_CONDITION); libsph is a shared library, so their static registrations run when it
// is loaded.
#include "sph/boundary/BoundaryConditionTable.hpp"
#include "sph/core/Selection.hpp"


namespace sph {

namespace {
SelectionTable<BoundaryConditionEntry>& table() {
  static SelectionTable<BoundaryConditionEntry> t("boundary condition", true);
  return t;
}
const bool listed = (table(), true); // in the catalogue from the start (sph/core/Selection.hpp)
} // namespace

void addBoundaryCondition(BoundaryConditionEntry entry) {
  Selectable s{entry.info.name, entry.info.description, {}};
  for (const auto& p : entry.info.parameters)
    s.parameters.push_back({p.name, parameterLengthText(p) + ", default 0", p.description});
  table().add(std::move(s), std::move(entry));
}

std::vector<const BoundaryConditionEntry*> boundaryConditions() {
  std::vector<const BoundaryConditionEntry*> v;
  for (const auto& e : table().entries()) v.push_back(&e.payload);
  return v;
}

const BoundaryConditionEntry* findBoundaryCondition(const std::string& name) {
  const auto* e = table().find(name);
  return e ? &e->payload : nullptr;
}

std::vector<std::string> markerTypeNames() {
  std::vector<std::string> n{"fluid"};
  for (const auto& name : table().names()) n.push_back(name);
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
