// DecomposedSolver<D>: an ISPH run on several ranks (mpirun -np N sphRun -case DIR), with the interface of
// IsphSolver that the run driver (sph/app/IsphCase.hpp) uses.
//
// Every rank owns the particles of its region (sph/parallel/Partition.hpp: Zoltan's recursive coordinate
// bisection, by particle count). Each step on a rank:
//   1. runs IsphSolver's step on the rank's working cloud: its own particles and copies of the others' within the
//      halo depth (sph/parallel/Halo.hpp), the support radius R, and for a wall particle its mirror distance
//      2 |x - b| plus R, plus h/2 for the motion within a step. Only the own rows are computed, the copies are
//      exchanged between the step's parts, and the pressure is solved as one system with hypre
//      (sph/linalg/DistributedPressureSolve.hpp);
//   2. keeps its own particles. When the next step sets the PPE preconditioner up anew (every
//      ppePreconditionerInterval steps, or after the iterations doubled), it sends those that left its region to
//      the region's rank, and when the largest rank holds more than decomposition.imbalance times the mean, the
//      regions are cut anew. In between the particles keep their ranks (the halo follows the bounding box of a
//      rank's own particles, wherever they went), so the PPE's rows keep their numbers and the distributed
//      solve reuses its preconditioner's set-up, as a single rank does;
//   3. prepares the next step's working cloud, halo and solver (so that the scene's modules, reference velocity
//      and row models are there to ask before the first step).
// Every rank checks the health of its own particles after each step (checkHealth); output, probes and
// checkpoints work on the whole cloud, gathered on the root when they need it (gather()), and so does the health
// verdict of a step that failed somewhere. A checkpoint so holds every particle in the case's order and restarts
// on any number of ranks.
#pragma once
#include "sph/parallel/Communicator.hpp"
#include "sph/parallel/Partition.hpp"
#include "sph/plugin/Registry.hpp"
#include "sph/solver/HealthGuard.hpp"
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

  // One step on every rank (collective). Its neighbour counts are this rank's (see checkHealth).
  StepInfo step();
  // Collective: the health check of the last step (sph/solver/HealthGuard.hpp), each rank's on its own particles.
  // When any fails, `global` is gathered and the root's verdict is the one-rank verdict of the whole cloud; every
  // rank's verdict is unhealthy then.
  HealthVerdict checkHealth(ParticleCloud<D>& global, const Box<D>& domain, const StepInfo& info,
                            const HealthLimits& limits) const;
  // The root's `global` takes every particle's fields (collective; the other ranks' is left alone).
  void gather(ParticleCloud<D>& global) const;
  // This rank's own particles after the last step, with every field of the whole cloud and globalIndex, each
  // one's index in the case.
  const ParticleCloud<D>& ownParticles() const { return own_; }

  double time() const { return time_; }
  long stepCount() const { return step_; }
  void setTime(double t, long step);
  const std::vector<char>& isFluid() const { return isFluid_; } // the case's order
  std::vector<std::string> activeModules() const { return solver_->activeModules(); }
  bool runs(const std::string& module) const { return solver_->runs(module); }
  std::vector<std::string> moduleNames() const { return solver_->moduleNames(); }
  bool energyBudget() const { return solver_->energyBudget(); }
  bool usesGmres() const { return solver_->usesGmres(); }
  std::vector<std::string> ppeLaplacianRowModels() const { return solver_->ppeLaplacianRowModels(); }
  double referenceVelocity() const { return solver_->referenceVelocity(); } // (over all ranks)
  double kineticEnergy() const { return solver_->kineticEnergy(); }         // (collective)
  // Collective: the root's holds the warm start in the case's order (with warmStart; without, its vectors are
  // empty and the warm start is in ownParticles(), as in a checkpoint's pieces); setCarriedState takes one in that
  // order.
  CarriedState carriedState(bool warmStart = true) const;
  void setCarriedState(const CarriedState& state);
  bool preconditionerRebuildDue() const { return solver_->preconditionerRebuildDue(); }
  double haloDepth() const { return depth_; }
  // This rank's halo: its copies in the last step, and the mean bytes and messages it sent per step (halo and
  // exchanges) in the steps of this process.
  Index copies() const;
  double bytesPerStep() const;
  double messagesPerStep() const;
  // Collective: per rank, its particles, copies and traffic per step; and the regions' cuts so far (one line
  // each, for the log).
  std::vector<std::string> trafficSummary() const;

private:
  void prepare(); // the working cloud, halo and solver of the next step, from the own particles
  void keepOwnParticles(); // own_ = the working cloud's own particles, with every field it has
  // On the root: the values of `fields` (per own particle) of every rank, in the case's order; elsewhere empty.
  std::vector<Eigen::VectorXd> inCaseOrder(const std::vector<Eigen::VectorXd>& fields) const;
  const Registry& registry_;
  IsphSettings<D> s_;
  BoundaryFactory boundaries_;
  Communicator comm_;
  Partition<D> partition_;
  ParticleCloud<D> own_; // with the fields globalIndex, pressureGuess, lastPressure, neighbourCount, truncatedSupport (last step's)
  std::vector<char> isFluid_;
  ParticleCloud<D> local_; // the next step's working cloud, its halo and solver
  std::unique_ptr<Halo<D>> halo_;
  std::unique_ptr<IsphSolver<D>> solver_;
  std::unique_ptr<DistributedPressureSolver> pressure_; // kept across steps with its preconditioner's set-up
  double depth_ = 0, time_ = 0, lastDt_ = 0, imbalance_ = 1.1;
  long step_ = 0, preconditionerAge_ = 1 << 30;
  int preconditionerIterations_ = 0;
  long long bytes_ = 0, messages_ = 0, steps_ = 0; // sent by this rank in the steps of this process
};

// `global` (the whole cloud, in the case's order) takes the particles of `pieces`, each with its globalIndex (the
// ranks' ownParticles(), or a checkpoint's pieces): positions, volumes, markers and every field but the decomposed
// run's own (globalIndex, the warm start, the neighbour counts). The warm start goes to guess and last (the case's
// order; zero for particles the pieces lack) when they are given.
template <int D>
void placeInCaseOrder(const ParticleCloud<D>& pieces, ParticleCloud<D>& global, Eigen::VectorXd* guess = nullptr,
                      Eigen::VectorXd* last = nullptr);

} // namespace sph
