// Particles sent between ranks with every field they carry: the halo's copies (sph/parallel/Halo.hpp), the
// migration of particles that crossed into another rank's region (Partition.hpp) and the gathering of the whole
// cloud on the root for output and checkpoints.
//
// A particle travels as one row of doubles: its position, volume, marker, then every scalar and vector field in
// name order. Every rank's cloud has the same fields (the ranks build them the same way), so the rows line up;
// a row of another width is refused.
#pragma once
#include "sph/core/ParticleCloud.hpp"
#include "sph/parallel/Communicator.hpp"

#include <vector>

namespace sph {

// Send rows[q] of `cloud` (indices, in that order) to rank q; returns what every rank sent here, by sending rank
// and in its order, with `cloud`'s fields. received (when given) gets the count per sending rank.
template <int D>
ParticleCloud<D> exchangeParticles(const Communicator& comm, const ParticleCloud<D>& cloud,
                                   const std::vector<std::vector<Index>>& rows, std::vector<Index>* received = nullptr);

// Every rank's particles on the root, by rank (an empty cloud with the fields elsewhere).
template <int D> ParticleCloud<D> gatherParticles(const Communicator& comm, const ParticleCloud<D>& cloud);

// The rows `keep` of a cloud (every field), in that order.
template <int D> ParticleCloud<D> selectParticles(const ParticleCloud<D>& cloud, const std::vector<Index>& keep);

} // namespace sph
