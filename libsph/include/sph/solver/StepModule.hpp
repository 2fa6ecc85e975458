// StepModule<D>: one part of the ISPH step (sph/solver/IsphSolver.hpp describes the method).
//
// The step is an ordered list of modules assembled from the scene: each registered module is asked whether the
// scene needs it (its factory returns nullptr otherwise), so a scene runs only its parts, e.g. no viscous term
// when nu = 0, no wall module in a periodic box, no shifting when it is off. The log's module list, the timing
// columns (log, postProcessing/timings.csv, sphBench) and IsphSolver::activeModules() all come from this list.
//
// A module is one file in libsph/src/solver/modules/ with one registration line,
//     SPH_STEP_MODULE(ViscousTerm, "viscosity", 400, "the predictor's viscous term nu lap u");
// the number is its place in the step (smaller runs first). The settings it reads it declares in the same file
// (SPH_PARAMETERS, sph/core/Parameters.hpp) and reads from StepScene::settings.parameters when it is made. It reads and writes the step's state (StepState):
// the cloud, the neighbour list, the stencils, the predicted velocity, ...; what lives from step to step (the
// particle order, the wall set-up, the pressure solve's warm start and preconditioner) is in SolverState.
#pragma once
#include "sph/boundary/BoundaryCondition.hpp"
#include "sph/linalg/PressurePreconditioner.hpp"
#include "sph/neighbours/VerletList.hpp"
#include "sph/operators/Operator.hpp"
#include "sph/operators/PointInterpolation.hpp"
#include "sph/operators/Stencil.hpp"
#include "sph/solver/IsphSolver.hpp"

#include <array>
#include <chrono>
#include <functional>
#include <optional>

namespace sph {

// What one step hands the next (owned by IsphSolver; the wall and order data are renewed by its useOrder).
template <int D> struct SolverState {
  std::unique_ptr<Operator<D>> ppeLaplacian, viscousLaplacian, gradient;
  bool sameLaplacian = false;
  // Cell order (step 0): order[k] is the caller's index of the particle the step calls k. fluid, walls and
  // the wall data are in cell order. Identity when reordering is off.
  std::vector<Index> order, inverseOrder; // inverseOrder[order[k]] = k
  std::vector<char> fluid;
  std::vector<Index> walls;                   // indices (cell order) of wall particles; k-th wall particle = wall slot k
  std::vector<Vec<D>> mirror;                 // per wall slot: its mirror point 2 b - x
  std::vector<Vec<D>> wallAcceleration;       // per wall slot: a(b) of its model (pressure condition)
  std::vector<WallPoints<D>> wallPoints;      // per model: the wall particles it owns (cell order)
  std::vector<std::vector<size_t>> wallSlots; // per model: the wall slot of each owned particle
  Eigen::VectorXd pressureGuess;              // warm start: the last solution (caller's order)
  Eigen::VectorXd lastPressure;               // the solution before it
  double lastDt = 0;
  std::unique_ptr<PressurePreconditioner> preconditioner; // refreshed every ppePreconditionerInterval steps
  long preconditionerAge = 1 << 30;
  Index lastPairCount = 0;          // the last neighbour list's pairs (its size hint for the next one)
  std::unique_ptr<VerletList<D>> neighbourCandidates; // the neighbour module's Verlet list (invalidated by a new order)
  int preconditionerIterations = 0; // iterations of the first solve after the last refresh
  // One rank of a decomposed run (null: a single rank): own[k] for the particles this rank computes (cell order;
  // the others are copies, sph/parallel/Halo.hpp), rows = fluid and own (the rows of the neighbour search).
  const Halo<D>* halo = nullptr;
  DistributedPressureSolver* distributedPressure = nullptr; // its PPE solve (kept by the caller across steps)
  std::vector<char> own, rows;
  bool owns(Index k) const { return own.empty() || own[size_t(k)]; }
  // The ranks the step's sums and maxima run over (a single rank's return their argument).
  const Communicator& ranks() const { return halo ? halo->comm() : Communicator::single(); }
  const std::vector<char>& searchedRows() const { return halo ? rows : fluid; }
};

// Where a fluid particle lies relative to a free surface (sph/solver/modules/FreeSurface.cpp); the output field
// kFreeSurfaceField (IsphSolver.hpp) holds the number.
enum class SurfaceLayer : unsigned char {
  Interior = 0, // full kernel support
  Near = 1,     // within the support radius of a surface particle: shifted along the surface only
  Surface = 2,  // on the surface: a Dirichlet row p = p_surface in the PPE
  Isolated = 3  // spray, too few neighbours for a local fit: moves ballistically (no pressure gradient, no viscosity)
};

// The free-surface module's findings for one step, in cell order (empty: the scene has no free surface).
template <int D> struct FreeSurfaceLayers {
  std::vector<SurfaceLayer> layer;                 // per particle (walls: Interior)
  Eigen::Matrix<double, D, Eigen::Dynamic> normal; // outward unit normal of Near, Surface and Isolated particles
  double pressure = 0;                             // the surface's pressure
  Eigen::Matrix<double, D, Eigen::Dynamic> kernelGradient; // sum_j V_j grad w_ij per fluid particle (0 with full support)
  double repulsion = 0; // c of the surface layers' repulsion, grad p_i += c max(p_i - p_s, 0) kernelGradient_i
  double offset = 0; // where it holds: at offset along n from a surface particle's centre (the PPE's surface rows)
  bool empty() const { return layer.empty(); }
  bool dirichlet(Index i) const { return !layer.empty() && layer[size_t(i)] >= SurfaceLayer::Surface; }
  bool nearSurface(Index i) const { return !layer.empty() && layer[size_t(i)] != SurfaceLayer::Interior; }
};

// One step's working data, in cell order.
template <int D> struct StepState {
  StepState(const IsphSettings<D>& s, SolverState<D>& sv, const Boundaries<D>& b, ParticleCloud<D>& c, StepInfo& i)
      : settings(s), solver(sv), boundaries(b), cloud(c), info(i) {}
  const IsphSettings<D>& settings;
  SolverState<D>& solver;
  const Boundaries<D>& boundaries;
  ParticleCloud<D>& cloud;
  StepInfo& info;
  Index n = 0;
  double h = 0, dt = 0;
  long stepsBefore = 0; // steps done before this one (0: the run's first step; a restart continues the count)
  // The time scheme (MidpointConfiguration.cpp): the fraction c of dt u^n the fluid has moved before the operators
  // were built (the projection moves it the rest of the way, x^n+1 = x^n + dt ((1 - theta) u^n + theta u^n+1)),
  // and whether this step's projection makes u^n+1 itself divergence-free (theta = 1 for this step).
  double moved = 0;
  bool fullProjection = false;
  NeighbourList<D> neighbours;
  Stencil ppeLaplacian, ownViscousLaplacian, gradient;
  const Stencil* viscousLaplacian = nullptr;
  Eigen::Matrix<double, D, Eigen::Dynamic> concentrationGradient; // shifting, from the pair geometry
  Stencil shiftingHessian; // shifting's quadratic correction (shifting.correction: quadratic), at the same geometry
  PointInterpolation<D> ties;                                      // walls: fluid values at the mirror points
  // Gives the wall particles their boundary-condition values of a velocity field (a no-op without walls).
  std::function<void(typename ParticleCloud<D>::VectorField&)> extendToWalls = [](auto&) {};
  std::optional<typename ParticleCloud<D>::VectorField> predicted; // u* (predictor terms add to it)
  Eigen::VectorXd divergence;                                       // of the velocity the projection corrects
  std::array<Eigen::VectorXd, D> pressureGradient;                  // grad p of this step (shifting's correction)
  FreeSurfaceLayers<D> surface;                                     // scenes with a free surface (else empty)
  // Density relaxation (DensityRelaxation.cpp): the divergence the projection gives each fluid row's w, alpha
  // (rho_i / rho_0 - 1) / dt (empty: divergence-free everywhere).
  Eigen::VectorXd targetDivergence;

  // u*, starting from u (with its wall values) the first time it is asked for.
  typename ParticleCloud<D>::VectorField& predictedVelocity() {
    if (!predicted) predicted = cloud.vector("velocity");
    return *predicted;
  }
  // A decomposed run's copies take their owners' values of a field (cell order); a no-op on a single rank.
  void exchange(Eigen::VectorXd& f) const {
    if (solver.halo) solver.halo->exchange(f, solver.inverseOrder);
  }
  void exchange(typename ParticleCloud<D>::VectorField& f) const {
    if (solver.halo) solver.halo->exchange(f, solver.inverseOrder);
  }
  // A sum over this rank's own particles, summed over the ranks.
  double sumOverRanks(double v) const { return solver.ranks().sum(v); }
  // Seconds since the last mark, added to the timing `name` (for modules with several timed parts).
  void split(const std::string& name);
  std::chrono::steady_clock::time_point mark = std::chrono::steady_clock::now();
};

template <int D> class StepModule {
public:
  virtual ~StepModule() = default;
  virtual void run(StepState<D>& state) = 0;
  // For the log's module list: the name with the module's choices, e.g. "viscosity(FULL_INVERSE2)".
  virtual std::string describe() const = 0;
};

// What a factory is told about the scene.
template <int D> struct StepScene {
  const IsphSettings<D>& settings;
  bool walls = false;        // the scene has wall particles
  std::vector<std::string> wallModels; // their markers and models, for the log
  std::string preconditioner; // the PPE preconditioner's name
  bool gmres = false;         // the PPE solver is GMRES (else BiCGSTAB)
  int ranks = 1;              // ranks of a decomposed run (the PPE is solved by hypre across them)
  const DistributedPressureSolver* distributedPressure = nullptr; // that solve (null on a single rank)
  const Registry* registry = nullptr; // the plugins, for a module that builds an operator of its own
  double referenceVelocity = 0;       // IsphSolver::referenceVelocity (0: none)
};

template <int D> using StepModuleFactory = std::function<std::unique_ptr<StepModule<D>>(const StepScene<D>&)>;

// One registered module: its place in the step and its factories (nullptr: the scene does not need it).
struct StepModuleFactories {
  int position = 0;
  StepModuleFactory<2> make2;
  StepModuleFactory<3> make3;
};

// The table (a SelectionTable, sph/core/Selection.hpp: name, description; `sphRun --list-plugins` lists it).
void addStepModule(Selectable info, StepModuleFactories factories);

// A registered module as the solver uses it: its name (the timing column), position and factory.
template <int D> struct StepModuleEntry {
  std::string name;
  int position = 0;
  StepModuleFactory<D> make;
};
// Registered modules, by position.
template <int D> std::vector<StepModuleEntry<D>> stepModules();

// Module<D>::create(scene) returns the module or nullptr.
template <template <int> class Module> bool registerStepModule(const std::string& name, int position, const std::string& description) {
  addStepModule({name, "at " + std::to_string(position) + ": " + description, {}}, {position, [](const StepScene<2>& s) { return Module<2>::create(s); },
                                          [](const StepScene<3>& s) { return Module<3>::create(s); }});
  return true;
}

#define SPH_STEP_MODULE_CAT2(a, b) a##b
#define SPH_STEP_MODULE_CAT(a, b) SPH_STEP_MODULE_CAT2(a, b)
#define SPH_STEP_MODULE(Module, name, position, description)                                                 \
  static const bool SPH_STEP_MODULE_CAT(sph_step_module_, __LINE__) =                                          \
      ::sph::registerStepModule<Module>(name, position, description)

} // namespace sph
