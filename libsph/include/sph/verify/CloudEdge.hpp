// The edge of a particle cloud and each particle's distance to it: the region an accuracy study on a user's cloud
// (sphVerify --points) separates into "interior" and "edge".
//
// Edge particles are those whose support fullness lambda_min(sum_j V_j grad w_ij (x) r_ij) is below
// kEdgeFullness (sph/operators/SupportShape.hpp, Marrone et al. 2010): on a lattice the outermost layer, under
// disorder up to eps = 0.2 the outermost layer and no interior particle. The distance of particle i to the edge is
// the distance to the nearest edge particle (a KD-tree over them, nanoflann); +infinity without edge particles.
#pragma once
#include "sph/neighbours/NeighbourList.hpp"

#include <vector>

namespace sph {

template <int D> std::vector<double> edgeDistances(const ParticleCloud<D>& cloud, const NeighbourList<D>& nl);

} // namespace sph
