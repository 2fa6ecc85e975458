// DecomposedSolver<D>: an ISPH run on several ranks (mpirun -np N sphRun -case DIR), with the interface of
// IsphSolver that the run driver (sph/app/IsphCase.hpp) uses.
//
// Every rank owns the particles of its region (sph/parallel/Partition.hpp: Zoltan's recursive coordinate
// bisection, by particle count). A step on a rank:
//   1. builds its working cloud, its own particles and copies of the others' within the halo depth
//      (sph/parallel/Halo.hpp): the support radius R, and for a wall particle its mirror distance 2 |x - b| plus R,
//      plus h/2 for the motion within a step;
//   2. runs IsphSolver's step on it (only the own rows computed, the copies exchanged between the step's parts,
//      the pressure solved as one system with hypre: sph/parallel/DistributedPressureSolve.hpp);
//   3. keeps its own particles, and sends those that left its region to the region's rank; when the largest rank
//      holds more than decomposition.imbalance times the mean, the regions are cut anew.
// Output, probes, the health check and checkpoints work on the whole cloud, gathered on the root after every step
// (gather()); a checkpoint so holds every particle in the case's order and restarts on any number of ranks.
#pragma once
#include "sph/parallel/Communicator.hpp"
#include "sph/parallel/Partition.hpp"
#include "sph/plugin/Registry.hpp"
#include "sph/solver/IsphSolver.hpp"

#include <functional>

namespace sph {

template <int D> class DecomposedSolver {
public:
  using BoundaryFactory = std::function<Boundaries<D>(const ParticleCloud<D>&)>;
  using CarriedState = typename IsphSolver<D>::CarriedState;
  // global: the whole cloud, the same on every rank (it gets the fields the solver adds, as IsphSolver's cloud
  // does); boundaries: the wall models of a cloud (by its markers).
  DecomposedSolver(const Registry& registry, IsphSettings<D> settings, ParticleCloud<D>& global,
                   BoundaryFactory boundaries, const Communicator& comm);
  ~DecomposedSolver();

  // One step on every rank (collective). neighbourCount and truncatedSupport of the result are in the case's
  // order on the root (for the health check), empty elsewhere.
  StepInfo step();
  // The root's `global` takes every particle's fields (collective; the other ranks' is left alone).
  void gather(ParticleCloud<D>& global) const;

  double time() const { return time_; }
  long stepCount() const { return step_; }
  void setTime(double t, long step) { time_ = t, step_ = step; }
  const std::vector<char>& isFluid() const { return isFluid_; } // the case's order
  std::vector<std::string> activeModules() const { return modules_; }
  bool runs(const std::string& module) const { return probe_->runs(module); }
  std::vector<std::string> ppeLaplacianRowModels() const { return probe_->ppeLaplacianRowModels(); }
  double referenceVelocity() const { return probe_->referenceVelocity(); }
  double kineticEnergy() const;
  // Collective: the root's holds the warm start in the case's order; setCarriedState takes one in that order.
  CarriedState carriedState() const;
  void setCarriedState(const CarriedState& state);
  bool preconditionerRebuildDue() const { return true; } // the distributed solve sets its preconditioner up every step
  double haloDepth() const { return depth_; }
  // Collective: per rank, its particles and copies in the last step and the mean bytes and messages it sent per
  // step; and the regions' cuts so far (one line each, for the log).
  std::vector<std::string> trafficSummary() const;

private:
  const Registry& registry_;
  IsphSettings<D> s_;
  BoundaryFactory boundaries_;
  Communicator comm_;
  Partition<D> partition_;
  ParticleCloud<D> own_; // with the fields globalIndex, pressureGuess, lastPressure
  std::vector<char> isFluid_;
  std::unique_ptr<IsphSolver<D>> probe_; // on the whole cloud, never stepped: the scene's modules and reference velocity
  std::vector<std::string> modules_;
  ParticleCloud<D> probeCloud_;
  double depth_ = 0, time_ = 0, lastDt_ = 0, imbalance_ = 1.1;
  long step_ = 0;
  Index lastCopies_ = 0;
  long long bytes_ = 0, messages_ = 0, steps_ = 0; // sent by this rank in the steps of this process
};

} // namespace sph
