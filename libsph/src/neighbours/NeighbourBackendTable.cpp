// The neighbour-search backends by name (see sph/neighbours/NeighbourList.hpp).
#include "sph/neighbours/NeighbourList.hpp"

namespace sph {

const SelectionTable<NeighbourBackend>& neighbourBackendTable() {
  static const SelectionTable<NeighbourBackend> t("neighbour search", {
      {{"cellList", "cell-linked list, cells of the support radius (CellListSearch.hpp)", {}}, NeighbourBackend::CellList},
      {{"kdTree", "nanoflann KD-tree radius search (KdTreeSearch.hpp)", {}}, NeighbourBackend::KdTree}});
  return t;
}

namespace {
const bool listed = (neighbourBackendTable(), true); // in the catalogue from the start (sph/core/Selection.hpp)
} // namespace

std::vector<std::string> neighbourBackendNames() { return neighbourBackendTable().names(); }

bool parseNeighbourBackend(const std::string& s, NeighbourBackend& b) { return neighbourBackendTable().lookup(s, b); }

} // namespace sph
