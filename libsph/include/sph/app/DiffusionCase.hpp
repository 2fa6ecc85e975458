// runDiffusionCase: the `diffusion` application (controlDict.application: diffusion),
//
//   d phi / dt = div(K grad phi) + s(x, t)   on the fluid particles,
//
// K a symmetric tensor field (constant/physics.yaml diffusivity, an expression per component), s the source, phi's
// initial value physics.fields.phi. The operator is one sparse matrix A built once on the fixed cloud
// (sph/operators/AnisotropicDiffusion.hpp): the hessian form K : grad grad phi + (div K) . grad phi with the
// schemes' hessian and gradient models (div K by sixth-order differences of K's expressions), or the twoGradients
// baseline div(K G phi). Boundary markers hold a Dirichlet value or a Neumann tie (physics.yaml
// boundaryConditions). Time schemes (system/diffusion.yaml timeScheme):
//   explicit        phi^{n+1} = phi^n + dt (A phi^n + s^n)
//   backwardEuler   (I - dt A) phi^{n+1} = phi^n + dt s^{n+1}
//   crankNicolson   (I - dt/2 A) phi^{n+1} = (I + dt/2 A) phi^n + dt/2 (s^n + s^{n+1})
//   steady          -A phi = s, one solve (endTime is not used)
// dt is controlDict.deltaT, or diffusionNumber * 2 / max_i sum_j |A_ij| (the Gershgorin bound of A's spectrum:
// the explicit scheme's stability limit for diffusionNumber <= 1 when A's Gershgorin discs lie in the left half
// plane), shortened to land on every write time; an explicit dt beyond that bound is refused. The implicit systems are solved by GMRES or BiCGSTAB with the
// PPE's preconditioners (ilu0, ilut, amg, twoLevel), set up once per dt.
//
// Output: VTK/<case>.pvd + .vtp (phi, and every field physics.fields evaluates at the write time, e.g. an exact
// solution), postProcessing/history.csv (per write: time, steps, min and max of phi over the fluid, the undershoot
// max(0, -min phi) / max |phi| (positivity: an anisotropic second-derivative scheme can violate the maximum
// principle), solver iterations, and the RMS and max error of each system/sample.yaml `analytic` comparison),
// postProcessing/deviation.md (the comparisons at the end) and postProcessing/timings.csv.
#pragma once
#include "sph/case/Case.hpp"
#include "sph/case/RunOptions.hpp"
#include "sph/plugin/Registry.hpp"

namespace sph {

void runDiffusionCase(const Case& c, const Registry& registry, const RunOptions& options);

} // namespace sph
