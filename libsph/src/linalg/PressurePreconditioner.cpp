// Pressure preconditioner by name (see sph/linalg/PressurePreconditioner.hpp).
#include "sph/linalg/PressurePreconditioner.hpp"

#include "sph/core/Error.hpp"

namespace sph {

namespace {
std::string joinedNames() {
  std::string s;
  for (const auto& n : pressurePreconditionerNames()) s += (s.empty() ? "" : ", ") + n;
  return s;
}
} // namespace

const std::vector<std::string>& pressurePreconditionerNames() {
  static const std::vector<std::string> names{"auto", "ilu0", "ilut", "amg", "twoLevel"};
  return names;
}

Index autoAmgAbove(int dimension) { return dimension >= 3 ? kAutoAmgAbove3D : kAutoAmgAbove; }

std::string resolvePressurePreconditioner(const std::string& name, Index unknowns, int dimension) {
  if (name != "auto") return name;
  return unknowns > autoAmgAbove(dimension) ? "amg" : "ilu0";
}

std::unique_ptr<PressurePreconditioner> makePressurePreconditioner(const std::string& name, Index unknowns, int dimension) {
  const std::string resolved = resolvePressurePreconditioner(name, unknowns, dimension);
  if (resolved == "ilut") return makeIlutPreconditioner();
  if (resolved == "ilu0") return makeIluZeroPreconditioner();
  if (resolved == "amg") return makeBoomerAmgPreconditioner();
  if (resolved == "twoLevel") return makeTwoLevelPreconditioner();
  throw UserError("unknown pressure preconditioner '" + name + "'", "valid: " + joinedNames());
}

} // namespace sph
