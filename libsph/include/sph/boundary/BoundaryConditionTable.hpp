// The boundary-condition table: every model a marker type can name, with its description and parameters,
// declared once. A model is one file in libsph/src/boundary/ holding its class template and one registration
// line,
//     SPH_BOUNDARY_CONDITION(FreeSlipWall, "slipWall", "free-slip wall: no normal flow, no shear");
// The case schema takes the valid marker types and their keys from the table, `sphRun --help-case` and
// `--list-plugins` describe it, and the ISPH application builds a marker's model from it.
#pragma once
#include "sph/boundary/BoundaryCondition.hpp"

#include <functional>

namespace sph {

struct BoundaryConditionInfo {
  std::string name;        // the marker type, as written in constant/geometry.yaml
  std::string description; // one line
  std::vector<BoundaryParameter> parameters;
};

struct BoundaryConditionEntry {
  BoundaryConditionInfo info;
  std::function<std::unique_ptr<BoundaryCondition<2>>(const BoundaryValues&)> make2;
  std::function<std::unique_ptr<BoundaryCondition<3>>(const BoundaryValues&)> make3;
};

// An entry whose factories construct Model<2> / Model<3> from the marker's values; Model<D>::parameters()
// declares the parameters.
template <template <int> class Model> BoundaryConditionEntry boundaryConditionEntry(std::string name, std::string description) {
  BoundaryConditionEntry e;
  e.info = {std::move(name), std::move(description), Model<2>::parameters()};
  e.make2 = [](const BoundaryValues& v) { return std::unique_ptr<BoundaryCondition<2>>(new Model<2>(v)); };
  e.make3 = [](const BoundaryValues& v) { return std::unique_ptr<BoundaryCondition<3>>(new Model<3>(v)); };
  return e;
}

// Adds a model to the table (a SelectionTable, sph/core/Selection.hpp) at static initialisation, through
// SPH_BOUNDARY_CONDITION, in libsph or in a plugin library when it is loaded; a duplicate name is an internal error.
void addBoundaryCondition(BoundaryConditionEntry entry);
// All models, sorted by name.
std::vector<const BoundaryConditionEntry*> boundaryConditions();
// The entry of `name`, or nullptr.
const BoundaryConditionEntry* findBoundaryCondition(const std::string& name);
// Marker types: "fluid" followed by every model name.
std::vector<std::string> markerTypeNames();
// The model of marker type `name` (which must be in the table; the case loader has checked it).
template <int D> std::unique_ptr<BoundaryCondition<D>> makeBoundaryCondition(const std::string& name, const BoundaryValues& values);

#define SPH_BOUNDARY_CONDITION_CAT2(a, b) a##b
#define SPH_BOUNDARY_CONDITION_CAT(a, b) SPH_BOUNDARY_CONDITION_CAT2(a, b)
#define SPH_BOUNDARY_CONDITION(Model, name, description)                                                      \
  static const bool SPH_BOUNDARY_CONDITION_CAT(sph_boundary_condition_, __LINE__) =                            \
      (::sph::addBoundaryCondition(::sph::boundaryConditionEntry<Model>(name, description)), true)

} // namespace sph
