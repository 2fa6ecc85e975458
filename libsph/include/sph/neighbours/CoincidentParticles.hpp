// CoincidentParticles: find particles that lie within a tolerance of another particle (a duplicated line in
// a particle file, a file region laid over a box region, ...), without an O(N^2) pair loop.
//
// The positions are binned into a grid whose cells are at least `tolerance` wide (and about the mean particle
// spacing); cells are sorted, and each particle is compared with the particles of its own cell and of the
// neighbouring cells it lies within `tolerance` of. Periodic directions of the box are wrapped: a particle
// within `tolerance` of a periodic face is also compared through its image. Non-finite positions are
// skipped (the readers report them). Expected cost O(N log N).
#pragma once
#include "sph/core/ParticleCloud.hpp"

#include <vector>

namespace sph {

// One coincident pair: `later` lies within `distance` < tolerance of `earlier` (earlier < later).
struct CoincidentPair {
  Index earlier = 0, later = 0;
  double distance = 0;
};

// Every particle that coincides with a particle of lower index, reported once (with the lowest such index),
// in increasing order of `later`; at most `maxPairs` entries.
template <int D>
std::vector<CoincidentPair> findCoincidentParticles(const std::vector<Vec<D>>& positions, const Box<D>& box,
                                                    double tolerance, size_t maxPairs = 1000);

} // namespace sph
