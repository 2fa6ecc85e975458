// IsphSolver<D>: incompressible SPH by projection (Cummins & Rudman 1999), with Fickian particle shifting
// (Lind et al. 2012; Skillen et al. 2013) and fixed wall particles whose pressure Neumann condition is part of
// the pressure Poisson matrix itself.
//
// One step (dt adaptive: min(cfl h / U, viscousNumber h^2 / nu, dtMax)):
//   0. the particles are put into cell order (cells of side h, row-major) for the step and back at its end;
//      the order is renewed on the preconditioner's refresh schedule (every ppePreconditionerInterval steps)
//   1. neighbour list; stencils of the chosen models (PPE Laplacian, viscous Laplacian, corrected gradient), of the
//      fluid rows only (a wall row of the PPE is a mirror tie, and no operator is applied at a wall particle)
//   2. wall ties: each wall particle w has a mirror point m(w) = 2 b_w - x_w in the fluid, b_w its closest
//      point on the boundary surface (sph/boundary/BoundaryCondition.hpp); MLS weights psi_wk from fluid
//      particles give  phi(m(w)) = sum_k psi_wk phi_k  (PointInterpolation, linear-exact)
//   3. velocity extension by each wall's boundary-condition model, e.g. no-slip u_w = 2 U(b_w) - u(m(w)), so
//      the velocity field extended into the wall is antisymmetric about it and takes the wall value on the wall
//   4. predictor   u*_i = u_i + dt (nu lap u_i + g)                                  (fluid rows)
//   5. PPE         sum_k a_ik (p_k - p_i) = rho/(theta dt) div w*_i,  w* = u + theta (u* - u)  (fluid rows;
//                  a = PPE stencil; theta = projectionTheta, 1 by default, so that w* = u*)
//                  p_w - sum_k psi_wk p_k = rho (g - a(b_w)) . (x_w - m(w))   (wall rows: dp/dn = rho (g - a).n,
//                  a the wall's acceleration, e.g. centripetal on a rotating cylinder)
//      assembled in one sparse matrix, solved by BiCGSTAB or GMRES (ppe.solver) + ilu0, ILUT, AMG or twoLevel
//      (ppe.preconditioner, refreshed every few steps) from a warm start (ppe.warmStart: the last two pressures
//      extrapolated, the last one, or their mean).
//      Rows sum to zero, so the constant is the null space: the zero-mean constraint closes the system
//      as a rank-one term (A + 1 w^T) p = b (w = fluid volume fractions), which spreads the incompatibility of
//      the non-symmetric system uniformly, like a Lagrange multiplier.
//   6. projection  u_i = u*_i - (dt/rho) grad p_i ;  move x_i += dt w_i,  w = (1 - theta) u^n + theta u
//      w is the divergence-free velocity. theta = 1 is the classical first-order projection: u^n+1 is the
//      orthogonal projection of u*, which takes (dt^2/2) |grad p|^2 of kinetic energy per step (25 % of nu in
//      Taylor-Green at Re = 1000, cfl 0.2). theta -> 1/2 makes the pressure's work vanish (Crank-Nicolson-like)
//      but the divergence of u^n+1, -(1 - theta)/theta that of u^n, is then no longer damped.
//      With every operator built at x^n while w belongs to the middle of the step, the step is first order in dt
//      for any theta; timeScheme: midpoint (sph/solver/modules/MidpointConfiguration.cpp) moves the fluid to
//      x^n + (1 - theta) dt u^n before step 1 and the rest of the way here, second order in dt with theta = 1/2.
//   7. shifting    dr_i = -D grad C_i, grad C_i = sum_j V_j [1 + R (w_ij/W(dx))^n] grad w_ij, D = A h |u_i| dt,
//                  |dr_i| <= maxShift dx; then u_i += dr_i . grad u_i, p_i += dr_i . grad p_i
// A scene with a free surface (freeSurface.enabled; sph/solver/modules/FreeSurface.cpp) finds the surface after
// step 1; its particles take the Dirichlet rows p_i = p_s in step 5 (no null space, so no zero-mean term and no
// mean removal), the layer below it shifts along the surface only (dr -= (dr . n) n), and isolated particles
// (spray) move ballistically.
// Step modules that a case does not need (shifting off, no body force, no viscosity) are not run.
#pragma once
#include "sph/boundary/BoundaryCondition.hpp"
#include "sph/core/Parameters.hpp"
#include "sph/operators/Operator.hpp"
#include "sph/plugin/Registry.hpp"
#include "sph/linalg/DistributedPressureSolver.hpp"
#include "sph/linalg/KrylovSolver.hpp"
#include "sph/parallel/Halo.hpp"

#include <array>
#include <functional>
#include <memory>

namespace sph {

// The output field that says which way of a composite PPE Laplacian (Operator::rowModelNames, e.g. EDGE_CUBIC)
// built each particle's row: the index into those names, -1 for a particle without a row (a wall). Present only
// with such a model.
inline constexpr const char* kLaplacianModelField = "laplacianModel";
// The output field of a free-surface scene: 0 interior, 1 near the surface, 2 on it, 3 isolated (spray).
inline constexpr const char* kFreeSurfaceField = "freeSurface";

// What a scene gives the solver from its case files: the physics, the kernel and models, the time-step limits.
// The solver's own controls (system/solver.yaml) are declared by the modules that read them, each in its own
// file (SPH_PARAMETERS, sph/core/Parameters.hpp), and arrive in `parameters`: "ppe.tolerance" (projection),
// "shifting.A" (shifting), "viscousNumber" (the solver's time step), ...
template <int D> struct IsphSettings {
  double density = 1.0, viscosity = 0.0;
  Vec<D> bodyForce = Vec<D>::Zero();
  KernelType kernel = KernelType::WendlandC2;
  double dx = 1.0, hOverDx = 1.3;
  NeighbourBackend backend = NeighbourBackend::CellList;
  std::string ppeLaplacian = "FULL_INVERSE2", viscousLaplacian = "FULL_INVERSE2", gradient = "CORRECTED_GRADIENT";
  ParameterSet ppeParameters, viscousParameters;
  double cfl = 0.2, dtMax = 1e300, dtFixed = 0.0;
  int ppePreconditionerInterval = 10; // steps between preconditioner refreshes (also when iterations double)
  Box<D> domain; // periodic directions; a fluid particle that leaves the box through a face is put back
  ParameterValues parameters = ParameterValues::defaults(kSolverSection);
};

// The wall particles of a scene and their models: modelOf[i] indexes `models` for a wall particle, -1 for a
// fluid one. Wall particles need the cloud's vector field "boundaryPoint" (their closest boundary point).
template <int D> struct Boundaries {
  std::vector<std::unique_ptr<BoundaryCondition<D>>> models;
  std::vector<std::string> names; // per model, for the log (the marker type)
  std::vector<int> modelOf;
  // All particles fluid (a periodic box).
  static Boundaries allFluid(Index n) {
    Boundaries b;
    b.modelOf.assign(size_t(n), -1);
    return b;
  }
};

// Seconds per part of the step, by step-module name in step order (sph/solver/StepModule.hpp), and "other" (the
// time step, the cell order, the statistics).
struct StepTimings {
  std::vector<std::pair<std::string, double>> parts;
  void add(const std::string& name, double seconds) {
    for (auto& [n, t] : parts)
      if (n == name) {
        t += seconds;
        return;
      }
    parts.emplace_back(name, seconds);
  }
  double total() const {
    double t = 0;
    for (const auto& p : parts) t += p.second;
    return t;
  }
  StepTimings& operator+=(const StepTimings& o) {
    for (const auto& [n, t] : o.parts) add(n, t);
    return *this;
  }
};

struct StepInfo {
  long step = 0;
  double time = 0, dt = 0, kineticEnergy = 0, maxSpeed = 0, maxDivergence = 0, ppeResidual = 0;
  int ppeIterations = 0;
  bool ppeConverged = true;
  Index illConditionedRows = 0;
  Index wallReflections = 0; // fluid particles put back inside after crossing a wall face
  bool neighbourSearch = true; // this step's neighbour list came from a new search (not the kept Verlet list)
  std::vector<int> neighbourCount; // per particle: neighbours in this step's list (for the health guard)
  std::vector<char> truncatedSupport; // per particle: on a free surface (the guard waives the lower neighbour bound)
  double fluidVolume = -1;            // free-surface scenes: the fluid's volume (FreeSurface.cpp); < 0 not measured
  double densityError = -1;           // density relaxation: the largest |rho_i / rho_0 - 1| (DensityRelaxation.cpp)
  Index limitedWallTies = 0;          // wall mirror points whose weights met the Lebesgue limit (Walls.cpp)
  Index positiveLaplacianRows = 0;    // PPE Laplacian rows blended with a positive model's (PositiveLaplacian.cpp)
  Index collidingParticles = 0;       // particles in a surface collision (SurfaceCollision.cpp)
  // energyBudget: the fluid's kinetic-energy change in each module (IsphSolver::moduleNames' order), and the
  // energy the viscous stresses dissipate in the step, dt sum_i V_i 2 rho nu S_i:S_i (-1: not measured)
  std::vector<double> energyChange;
  double viscousDissipation = -1;
  struct {
    bool measured = false;            // this step ran the projection monitor (ppe.monitorInterval)
    double multiplier = 0, mu = 0;    // lambda of I - M / theta of largest modulus, and mu = theta (1 - lambda)
    std::array<double, 3> peak{};     // where its mode peaks
  } projectionMonitor;                // (PressureProjection.cpp)
  StepTimings timings;
};

template <int D> class IsphSolver {
public:
  // cloud: all particles; its vector field "velocity" is the initial velocity. A referenceVelocity of 0 in the
  // settings becomes the largest wall speed.
  // halo: one rank of a decomposed run (sph/parallel/Halo.hpp): the cloud is the rank's working cloud, its own
  // particles first; only their rows are computed, the copies take their owners' values between the parts of the
  // step, the pressure is solved as one distributed system, and the step's statistics (dt, maxima, energy) are
  // over all ranks. Null: a single rank.
  // pressure (with a halo): the distributed PPE solve, held by the caller so that its preconditioner's set-up
  // outlives this solver; an empty one is made here (the preconditioner and Krylov solver the settings name).
  // Between steps, a solver that takes a kept set-up (setCarriedState) must be on the same particles per rank in
  // the same order, own particles first; after they moved between ranks, the caller invalidates it.
  IsphSolver(const Registry& registry, IsphSettings<D> settings, ParticleCloud<D>& cloud, Boundaries<D> boundaries,
             const Halo<D>* halo = nullptr, std::unique_ptr<DistributedPressureSolver>* pressure = nullptr);
  ~IsphSolver();

  StepInfo step();
  double time() const { return time_; }
  long stepCount() const { return step_; }
  void setTime(double t, long step) { time_ = t; step_ = step; }
  const std::vector<char>& isFluid() const { return isFluid_; }
  // The modules the step runs, in order, as the log shows them: "neighbours", "viscosity(FULL_INVERSE2)", ...
  std::vector<std::string> activeModules() const;
  bool runs(const std::string& module) const; // the step includes the module registered under this name
  std::vector<std::string> moduleNames() const; // the modules' timing names, in step order
  bool energyBudget() const;                    // StepInfo::energyChange and viscousDissipation are measured
  // The ways the PPE Laplacian builds a row, as kLaplacianModelField numbers them (empty: one way).
  std::vector<std::string> ppeLaplacianRowModels() const;
  double kineticEnergy() const;
  // Velocity of every particle with walls holding their no-slip extension (for probes and output).
  const ParticleCloud<D>& cloud() const { return cloud_; }
  double smoothingLength() const { return s_.hOverDx * s_.dx; }
  // Velocity scale of the time step before the flow develops: referenceVelocity, or the largest wall speed.
  double referenceVelocity() const { return referenceVelocity_; }
  bool usesGmres() const { return gmres_; } // the PPE's Krylov solver (ppe.solver, auto resolved)

  // Restart (sph/formats/Checkpoint.hpp). Besides the cloud, one step hands the next: time, step count, the PPE
  // warm start with what it is extrapolated from, and the preconditioner schedule (age, iterations of its first solve). The preconditioner's
  // factors are not part of it: after setCarriedState() the next step rebuilds them. preconditionerRebuildDue()
  // is true when the next step rebuilds them anyway, by its schedule; a run restarted from a state saved there
  // takes exactly the steps of the uninterrupted run, bit for bit.
  struct CarriedState {
    double time = 0;
    long step = 0;
    Eigen::VectorXd pressureGuess, lastPressure; // warm start and the solution before it (extrapolation)
    double lastDt = 0;
    long preconditionerAge = 0;
    int preconditionerIterations = 0;
  };
  CarriedState carriedState() const;
  void setCarriedState(const CarriedState& state);
  bool preconditionerRebuildDue() const;

private:
  void useOrder(std::vector<Index> order); // the particle order of the next steps (see step 0)
  struct Impl;
  std::unique_ptr<Impl> impl_;
  IsphSettings<D> s_;
  ParticleCloud<D>& cloud_;
  std::vector<char> isFluid_;
  Boundaries<D> boundaries_;
  std::vector<Vec<D>> wallVelocity_; // per particle (caller's order): U(b) of a wall particle, for the time step
  double time_ = 0;
  long step_ = 0;
  double viscousNumber_ = 0, referenceVelocity_ = 0;
  bool reorderParticles_ = true, gmres_ = false;
  const Halo<D>* halo_ = nullptr;
};

} // namespace sph
