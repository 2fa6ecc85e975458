// Pressure preconditioner by name (see sph/linalg/PressurePreconditioner.hpp).
#include "sph/linalg/PressurePreconditioner.hpp"


namespace sph {

const SelectionTable<PreconditionerFactory>& pressurePreconditionerTable() {
  static const SelectionTable<PreconditionerFactory> t(
      "pressure preconditioner",
      {{{"auto", "ilu0 up to 20000 particles in 2D and 200000 in 3D, amg above", {}}, nullptr},
       {{"ilu0", "zero-fill incomplete LU (IluZeroPreconditioner.cpp), the cheapest set-up", {}}, makeIluZeroPreconditioner},
       {{"ilut", "Eigen IncompleteLUT (IlutPreconditioner.cpp)", {}}, makeIlutPreconditioner},
       {{"amg", "algebraic multigrid: hypre BoomerAMG's hierarchy, libsph's threaded V-cycle (BoomerAmgPreconditioner.cpp)", {}},
        makeBoomerAmgPreconditioner},
       {{"amgStandard", "amg without the level of aggressive coarsening: a larger hierarchy, fewer iterations on strongly "
                        "anisotropic operators (cases/anisotropicSteady)", {}},
        makeStandardBoomerAmgPreconditioner},
       {{"twoLevel", "ilu0 plus a coarse correction on aggregates of ~25 rows (TwoLevelPreconditioner.cpp)", {}},
        makeTwoLevelPreconditioner}});
  return t;
}

namespace {
const bool listed = (pressurePreconditionerTable(), true); // in the catalogue from the start (sph/core/Selection.hpp)
} // namespace

std::vector<std::string> pressurePreconditionerNames() { return pressurePreconditionerTable().names(); }

Index autoAmgAbove(int dimension) { return dimension >= 3 ? kAutoAmgAbove3D : kAutoAmgAbove; }

std::string resolvePressurePreconditioner(const std::string& name, Index unknowns, int dimension) {
  if (name != "auto") return name;
  return unknowns > autoAmgAbove(dimension) ? "amg" : "ilu0";
}

std::unique_ptr<PressurePreconditioner> makePressurePreconditioner(const std::string& name, Index unknowns, int dimension) {
  return pressurePreconditionerTable().get(resolvePressurePreconditioner(name, unknowns, dimension)).payload();
}

} // namespace sph
