// Geometry: turn a case's geometry description (constant/geometry.yaml) into particles.
//
// Regions are processed in order. A box region fills [min, max] with a cell-centred lattice of spacing dx
// (x = min + (i + 1/2) dx; every box length must be a whole multiple of dx), each particle with volume dx^D
// and the region's marker id; `layers: n` keeps only the n outermost lattice layers (a wall shell; faces
// in periodic domain directions get no layers). A file region loads particles from CSV (sph/formats/
// ParticleFile.hpp) or VTP. Regions paint over earlier ones: a box region removes earlier particles whose
// lattice site lies inside its footprint, so walls can be a full box overwritten by the fluid box.
// Shape regions (circle, annulus, sphere, cylinder) are rings or shells dx apart (see Geometry.cpp); a wall
// shape is `layers` of them on the side of its surface away from the fluid. Wall particles (non-fluid markers)
// carry the vector field "boundaryPoint": the closest point of their shape's surface, or, for box and file
// regions, of the domain box's non-periodic faces (sph/boundary/BoundaryCondition.hpp).
// Optional disorder moves each particle by a uniform random amount in [-eps dx, eps dx] per coordinate,
// drawn from std::mt19937_64 seeded with the region's seed (deterministic). All particles must lie in the
// domain box; an empty result is an error, and so are two particles closer than coincidenceTolerance() dx
// (a duplicated line in a particle file, a file region laid over a box region) and a geometry of more than
// particleLimit() particles (a typo such as `spacing: 1e-7` is refused before any memory is taken).
#pragma once
#include "sph/core/ParticleCloud.hpp"
#include "sph/case/Case.hpp"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace sph {

// Build all particles of the case; throws sph::UserErrors.
template <int D> ParticleCloud<D> buildParticles(const Case& c);
// Same, appending errors instead of throwing (used by loadCase to collect everything at once).
template <int D> ParticleCloud<D> buildParticles(const Case& c, std::vector<UserError>& errors);

// Largest number of particles a geometry may generate (default 100 000 000). setParticleLimit changes it for
// the whole process (the fuzz targets lower it to keep every input fast).
Index particleLimit();
void setParticleLimit(Index limit);

// Two particles closer than this many particle spacings are "coincident" (1e-6).
constexpr double coincidenceTolerance() { return 1e-6; }

// The domain box (min, max, periodic flags) of the case.
template <int D> Box<D> domainBox(const Case& c);

// Marker table: name -> marker (id, type, value).
std::map<std::string, Marker> markerTable(const Case& c);
// Marker by id, or nullptr.
const Marker* markerById(const Case& c, int id);

// Number of lattice cells of spacing dx in `length`, or nullopt if length/dx is not within 1e-6 of a
// positive integer.
std::optional<Index> latticeCells(double length, double dx);

// Cell-centred lattice filling [lo, lo + n dx] (n cells per direction), volume dx^D, marker `marker`.
template <int D>
ParticleCloud<D> latticeBox(const Vec<D>& lo, const Eigen::Matrix<Index, D, 1>& n, double dx, int marker);

} // namespace sph
