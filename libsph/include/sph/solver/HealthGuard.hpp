// HealthGuard: the per-step check of an ISPH run.
//
// After every step, in this order (the first failing check is reported, with every particle failing it):
//   1. velocity, pressure and position of every fluid particle finite;
//   2. speed below maxSpeed (when maxSpeed > 0: controlDict's maxSpeedFactor times the reference velocity);
//   3. every fluid particle inside the domain (periodic directions wrapped, wall faces with a tolerance of
//      one spacing);
//   4. every fluid particle's neighbour count within [minNeighbours, maxNeighbours] (defaultNeighbourBounds:
//      at least the (D+1)(D+2)/2 points a second-order local fit needs, at most 3 times the count of a regular
//      lattice in the support); the lower bound is waived on a free surface (StepInfo::truncatedSupport), where
//      a droplet with few neighbours is spray, not a failure;
//   5. finite sums of kinetic energy and of fluid volume;
//   6. PPE converged (a residual up to maxPpeResidual is tolerated).
// The verdict carries a one-line message "step N (t = T): <field> is not healthy at particle i (x = ...,
// <value>) and k more" that the run reports before exiting non-zero, and a hint at the likely remedy (a smaller
// time step for fields that blew up; a larger h/dx for too few neighbours).
#pragma once
#include "sph/solver/IsphSolver.hpp"

#include <climits>
#include <string>
#include <vector>

namespace sph {

struct HealthLimits {
  double maxSpeed = 0; // 0: no bound
  int minNeighbours = 0, maxNeighbours = INT_MAX;
  double maxPpeResidual = 1e-3;
  double spacing = 1.0; // tolerance of the domain check
};

// [(D+1)(D+2)/2, 3 x lattice count] for kernel support radius `radius` and spacing dx.
template <int D> std::pair<int, int> defaultNeighbourBounds(double radius, double dx);

struct HealthVerdict {
  std::string field;            // empty: healthy
  std::vector<Index> offenders; // particles failing the check (empty for the sums and the PPE)
  std::string message;          // one line (empty: healthy)
  std::string hint;             // what to try, e.g. "try a smaller cfl or deltaT"
  bool healthy() const { return field.empty(); }
};

template <int D>
HealthVerdict checkHealth(const ParticleCloud<D>& cloud, const std::vector<char>& isFluid, const Box<D>& domain,
                          const StepInfo& info, const HealthLimits& limits);

} // namespace sph
