// secondRing: a wider neighbourhood of particle i than its list row, without a new search: i's neighbours and
// their neighbours within `radius` (at most twice the list's support radius), sorted by index, with
//   r_ik = r_ij + r_jk   (the list's minimum-image pair vectors, so periodic directions need no box).
// It holds every particle within `radius` of i that lies within one support radius of one of i's neighbours: on a
// lattice or a particle cloud without holes that is every particle within `radius`. A neighbour j whose row the
// list did not search (NeighbourSettings::rows) contributes itself but not its neighbours.
// `seen` is caller-owned scratch of one int per particle, initialised to -1 and reused across rows.
#pragma once
#include "sph/neighbours/NeighbourList.hpp"

#include <algorithm>

namespace sph {

template <int D>
void secondRing(Index i, const NeighbourList<D>& nl, double radius, std::vector<int>& seen, std::vector<PairCandidate<D>>& out) {
  SPH_CHECK(radius <= 2.0 * nl.radius, "second-ring radius " << radius << " beyond twice the support " << nl.radius);
  out.clear();
  const double r2 = radius * radius;
  const int self = int(i);
  seen[size_t(i)] = self;
  for (Index p = nl.begin(i); p < nl.end(i); ++p) {
    seen[size_t(nl.neighbour[size_t(p)])] = self;
    out.push_back({nl.neighbour[size_t(p)], nl.rij.col(p)}); // within the support, so within radius
  }
  for (Index p = nl.begin(i); p < nl.end(i); ++p) {
    const Index j = nl.neighbour[size_t(p)];
    for (Index q = nl.begin(j); q < nl.end(j); ++q) {
      const int k = nl.neighbour[size_t(q)];
      if (seen[size_t(k)] == self) continue;
      seen[size_t(k)] = self;
      const Vec<D> r = nl.rij.col(p) + nl.rij.col(q);
      if (r.squaredNorm() < r2) out.push_back({k, r});
    }
  }
  std::sort(out.begin(), out.end(), [](const PairCandidate<D>& a, const PairCandidate<D>& b) { return a.j < b.j; });
}

} // namespace sph
