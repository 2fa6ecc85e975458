// Partition<D>: which rank owns which particles, by recursive coordinate bisection (RCB, Berger & Bokhari 1987)
// from Zoltan (Sandia; Debian libtrilinos-zoltan-dev), weighted by particle count.
//
// balance() cuts the domain anew so that every rank holds the same number of particles, and sends each particle to
// the rank of its region; migrate() keeps the cuts and sends only the particles that moved out of this rank's
// region (Zoltan_LB_Point_Assign). A run balances at its start and again when the largest rank holds more than
// `imbalance` times the mean (decomposition.imbalance, system/solver.yaml).
#pragma once
#include "sph/core/ParticleCloud.hpp"
#include "sph/parallel/Communicator.hpp"

#include <memory>

namespace sph {

template <int D> class Partition {
public:
  explicit Partition(const Communicator& comm);
  ~Partition();
  Partition(const Partition&) = delete;
  Partition& operator=(const Partition&) = delete;

  // New cuts over every rank's particles; returns the number of particles this rank sent away.
  Index balance(ParticleCloud<D>& own);
  // Particles outside this rank's region go to their region's rank; returns the number sent away.
  Index migrate(ParticleCloud<D>& own);
  // The largest rank's particle count over the mean (1: balanced).
  double imbalance(Index own) const;
  int balances() const { return balances_; }
  bool hasCuts() const { return balances_ > 0; }

private:
  struct Zoltan;
  Communicator comm_;
  std::unique_ptr<Zoltan> zoltan_;
  int balances_ = 0;
};

} // namespace sph
