// The kernels by name (see sph/kernels/Kernels.hpp; formulas in its header comment).
#include "sph/kernels/Kernels.hpp"

namespace sph {

const SelectionTable<KernelType>& kernelTable() {
  static const SelectionTable<KernelType> t("kernel", {
      {{"cubicSpline", "cubic B-spline (Monaghan & Lattanzio 1985), support 2h", {}}, KernelType::CubicSpline},
      {{"quinticSpline", "quintic B-spline (Morris et al. 1997), support 3h", {}}, KernelType::QuinticSpline},
      {{"wendlandC2", "Wendland C2 (Wendland 1995), support 2h", {}}, KernelType::WendlandC2},
      {{"wendlandC4", "Wendland C4 (Wendland 1995), support 2h", {}}, KernelType::WendlandC4}});
  return t;
}

namespace {
const bool listed = (kernelTable(), true); // in the catalogue from the start (sph/core/Selection.hpp)
} // namespace

std::vector<std::string> kernelNames() { return kernelTable().names(); }

bool parseKernel(const std::string& s, KernelType& out) { return kernelTable().lookup(s, out); }

std::string kernelName(KernelType t) { return kernelTable().nameOf(t); }

} // namespace sph
