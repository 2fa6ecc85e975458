// Pressure preconditioner by name (see sph/solver/PressurePreconditioner.hpp).
#include "sph/solver/PressurePreconditioner.hpp"

#include "sph/core/Error.hpp"

namespace sph {

const std::vector<std::string>& pressurePreconditionerNames() {
  static const std::vector<std::string> names{"ilut", "amg"};
  return names;
}

std::unique_ptr<PressurePreconditioner> makePressurePreconditioner(const std::string& name) {
  if (name == "ilut") return makeIlutPreconditioner();
  if (name == "amg") return makeBoomerAmgPreconditioner();
  throw UserError("unknown pressure preconditioner '" + name + "'", "valid: ilut, amg");
}

} // namespace sph
