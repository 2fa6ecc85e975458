// Halo<D>: a rank's working cloud in a decomposed run, and the exchanges that keep its copies current.
//
// The rank's own particles come first, in their order; after them, copies ("ghosts") of every other rank's
// particles within `depth` of the box around the rank's own (the minimum image in periodic directions, so a
// copy keeps its owner's coordinates and the neighbour search pairs it across the periodic face as it pairs
// any two particles). The depth must cover every stencil and wall tie of an own row: the support radius, and
// for a wall particle the distance to its mirror point plus the support radius there.
//
// During a step only the own rows are computed (the copies have no rows); exchange() gives the copies their
// owners' values of a field between the parts of the step that read them (sph/solver/StepModule.hpp).
#pragma once
#include "sph/core/ParticleCloud.hpp"
#include "sph/parallel/Communicator.hpp"

#include <vector>

namespace sph {

template <int D> class Halo {
public:
  // local: the working cloud (own particles, then the copies, by owning rank).
  Halo(const Communicator& comm, const ParticleCloud<D>& own, const Box<D>& domain, double depth, ParticleCloud<D>& local);

  const Communicator& comm() const { return comm_; }
  Index owned() const { return owned_; }
  Index copies() const { return copies_; }
  bool own(Index i) const { return i < owned_; } // i: index in the working cloud as built
  // The copies take their owners' values of f. where[i] is the row of f that holds the working cloud's particle i
  // (a step in cell order passes its inverse order; empty: row i).
  void exchange(Eigen::VectorXd& f, const std::vector<Index>& where = {}) const;
  void exchange(typename ParticleCloud<D>::VectorField& f, const std::vector<Index>& where = {}) const;
  // What this rank has sent since the halo was built (the copies themselves, then every exchange): bytes and
  // messages (one per peer with a non-empty list and exchange).
  long long bytesSent() const { return bytesSent_; }
  long long messagesSent() const { return messagesSent_; }

private:
  void exchangeColumns(double* data, Index rows, int columns, const std::vector<Index>& where) const;
  Communicator comm_;
  Index owned_ = 0, copies_ = 0;
  std::vector<std::vector<Index>> send_; // per rank: own particles it holds copies of
  std::vector<Index> received_;          // per rank: copies it sent here (contiguous after the own particles)
  void count(int columns) const;
  mutable long long bytesSent_ = 0, messagesSent_ = 0;
};

} // namespace sph
