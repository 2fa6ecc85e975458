// The boundary-condition table (see sph/boundary/BoundaryConditionTable.hpp). One line per model.
#include "sph/boundary/BoundaryConditionTable.hpp"
#include "sph/boundary/FreeSlipWall.hpp"
#include "sph/boundary/NoSlipWall.hpp"
#include "sph/core/Error.hpp"

namespace sph {

const std::vector<BoundaryConditionEntry>& boundaryConditions() {
  static const std::vector<BoundaryConditionEntry> table{
      boundaryConditionEntry<NoSlipWall>("wall", "no-slip wall: fixed, moving with `value`, or rotating with `angularVelocity` about `centre`"),
      boundaryConditionEntry<NoSlipWall>("lid", "no-slip wall moving with `value` (the same model as wall)"),
      boundaryConditionEntry<FreeSlipWall>("slipWall", "free-slip wall: no normal flow, no shear"),
  };
  return table;
}

const BoundaryConditionEntry* findBoundaryCondition(const std::string& name) {
  for (const auto& e : boundaryConditions())
    if (e.info.name == name) return &e;
  return nullptr;
}

std::vector<std::string> markerTypeNames() {
  std::vector<std::string> n{"fluid"};
  for (const auto& e : boundaryConditions()) n.push_back(e.info.name);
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
