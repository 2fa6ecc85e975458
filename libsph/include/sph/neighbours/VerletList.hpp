// VerletList<D>: a neighbour list kept across steps (Verlet 1967), as a set of candidate pairs within the
// support radius R plus a skin s, searched at positions x0.
//
// While every particle has moved less than s/2 since x0, a pair within R now was within R + s at x0:
// |r_ij(x0)| <= |r_ij(x)| + |x_i - x0_i| + |x_j - x0_j| < R + s. The step's list is then the candidates within R
// (filterNeighbourList), the same list bit for bit as a new search, at the cost of one test per candidate and
// the kernel values of the kept pairs. A new search is made when a particle has moved s/2 or more, when the
// particles, their order, the searched rows or the list's settings change, after invalidate(), and always
// with s = 0. A periodic length too short for R + s (it must exceed 2 (R + s)) shrinks the skin to fit.
#pragma once
#include "sph/neighbours/NeighbourList.hpp"

namespace sph {

template <int D> class VerletList {
public:
  // skin: s in units of the smoothing length h (0: a new search at every update)
  explicit VerletList(double skin = 0) : skinOverH_(skin) {}

  // The neighbour list of the cloud as it is now (see above).
  NeighbourList<D> update(const ParticleCloud<D>& cloud, const Box<D>& box, const NeighbourSettings& s);
  // The next update searches again (the particles were reordered, added or removed).
  void invalidate() { valid_ = false; }

  long searches() const { return searches_; } // updates that searched
  long reuses() const { return reuses_; }     // updates that filtered the kept candidates
  double skin() const { return skinOverH_; }
  Index candidateCount() const { return candidates_.pairCount(); }

private:
  bool reusable(const ParticleCloud<D>& cloud, const Box<D>& box, const NeighbourSettings& s, double halfSkin) const;
  double skinOverH_;
  bool valid_ = false;
  PairPattern candidates_;
  Eigen::Matrix<double, Eigen::Dynamic, D> searchedAt_; // x0
  double h_ = 0, skinUsed_ = 0;                          // of the kept candidates
  KernelType kernel_ = KernelType::WendlandC2;
  NeighbourBackend backend_ = NeighbourBackend::CellList;
  long searches_ = 0, reuses_ = 0;
};

} // namespace sph
