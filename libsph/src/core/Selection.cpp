// The catalogue of selection tables (see sph/core/Selection.hpp).
#include "sph/core/Selection.hpp"

#include <algorithm>

namespace sph {

namespace {
std::vector<SelectionKind>& catalogue() {
  static std::vector<SelectionKind> c;
  return c;
}
} // namespace

void addSelectionKind(SelectionKind kind) { catalogue().push_back(std::move(kind)); }

void removeSelectionKind(const void* owner) {
  auto& c = catalogue();
  c.erase(std::remove_if(c.begin(), c.end(), [&](const SelectionKind& k) { return k.owner == owner; }), c.end());
}

std::vector<SelectionKind> selectionKinds() { return catalogue(); }

} // namespace sph
