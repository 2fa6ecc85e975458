// ISPH projection step (see sph/solver/IsphSolver.hpp for the method).
#include "sph/solver/IsphSolver.hpp"
#include "sph/solver/StepModule.hpp"
#include "sph/linalg/KrylovSolver.hpp"
#include "sph/linalg/PressurePreconditioner.hpp"
#include "sph/operators/VelocityGradient.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <numeric>

namespace sph {

namespace {
using clk = std::chrono::steady_clock;

// Particles sorted by the cell (side h) they lie in, cells in row-major order (x fastest); ties keep their
// index order, so the result depends on the positions only.
template <int D> std::vector<Index> cellOrder(const ParticleCloud<D>& X, double cell) {
  const Index n = X.size();
  std::vector<Index> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), Index(0));
  if (n == 0) return order;
  const Vec<D> lo = X.position.colwise().minCoeff().transpose();
  const Vec<D> hi = X.position.colwise().maxCoeff().transpose();
  std::array<std::int64_t, D> cells{};
  for (int d = 0; d < D; ++d) cells[size_t(d)] = std::int64_t((hi[d] - lo[d]) / cell) + 1;
  std::vector<std::int64_t> key(static_cast<size_t>(n));
  for (Index i = 0; i < n; ++i) {
    std::int64_t k = 0;
    for (int d = D - 1; d >= 0; --d)
      k = k * cells[size_t(d)] + std::clamp<std::int64_t>(std::int64_t((X.position(i, d) - lo[d]) / cell), 0, cells[size_t(d)] - 1);
    key[size_t(i)] = k;
  }
  std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) { return key[size_t(a)] < key[size_t(b)]; });
  return order;
}

// Puts a cloud into cell order for the scope of one step and back into the caller's order at its end (also
// when the step throws), so that callers, output and checkpoints never see the step's order.
template <int D> class CellOrderScope {
public:
  // back: the inverse of order (back[order[k]] = k)
  CellOrderScope(ParticleCloud<D>& X, const std::vector<Index>& order, const std::vector<Index>& back)
      : X_(X), back_(back) {
    X_.permute(order);
  }
  ~CellOrderScope() { restore(); }
  void restore() {
    if (done_) return;
    X_.permute(back_);
    done_ = true;
  }

private:
  ParticleCloud<D>& X_;
  const std::vector<Index>& back_;
  bool done_ = false;
};

double since(clk::time_point& t) {
  const auto now = clk::now();
  const double s = std::chrono::duration<double>(now - t).count();
  t = now;
  return s;
}
} // namespace

// The solver's own controls: the time step and the particle order.
SPH_PARAMETERS(kSolverSection,
               ParameterGroup("", "time step and particle order", 0)
                   .number("viscousNumber", 0.125, "dt <= viscousNumber h^2 / nu", ParameterRange().greaterThan(0).atMost(0.5))
                   .flag("reorderParticles", true,
                         "work in cell order (memory locality, banded PPE); output stays in the original order")
                   .number("referenceVelocity", 0.0, "velocity scale for dt before the flow develops (0: from the walls)",
                           ParameterRange().atLeast(0))
                   .flag("energyBudget", false,
                         "log the fluid's kinetic-energy change in each step module and the viscous dissipation "
                         "2 rho nu S:S dV dt (S from the step's gradient stencil) as columns of postProcessing/log.csv: "
                         "where a scheme loses energy that the physics does not"));

template <int D> struct IsphSolver<D>::Impl {
  SolverState<D> state;
  std::vector<std::pair<std::string, std::unique_ptr<StepModule<D>>>> modules; // (timing name, module), in step order
  bool energyBudget = false;
};

namespace {
// sum_i 1/2 rho V_i |u_i|^2 over the particles i < n that `counts`, serially (the same bits on any thread count).
template <class Field, class Counts>
double kineticEnergyOf(const Field& u, const Eigen::VectorXd& volume, double density, Index n, Counts&& counts) {
  double ke = 0;
  for (Index i = 0; i < n; ++i)
    if (counts(i)) ke += 0.5 * density * volume[i] * u.row(i).squaredNorm();
  return ke;
}

// The kinetic energy of the own fluid particles, in the step's (cell) order, summed over the ranks: of the
// predicted velocity u* from the first predictor term until the projection, else of the velocity.
template <int D> double fluidKineticEnergy(const StepState<D>& st, bool projected) {
  const auto& u = st.predicted && !projected ? *st.predicted : st.cloud.vector("velocity");
  return st.solver.ranks().sum(kineticEnergyOf(u, st.cloud.volume, st.settings.density, st.n,
                                               [&](Index i) { return st.solver.fluid[size_t(i)] && st.solver.owns(i); }));
}

// The rate of viscous dissipation, sum_i V_i 2 rho nu S_i:S_i, S from the step's gradient stencil (the walls'
// extended velocities in the near-wall rows), summed serially.
template <int D> double viscousDissipation(const StepState<D>& st) {
  const std::vector<Eigen::VectorXd> g = velocityGradient<D>(st.gradient, st.cloud.vector("velocity"));
  double sum = 0;
  for (Index i = 0; i < st.n; ++i)
    if (st.solver.fluid[size_t(i)] && st.solver.owns(i)) sum += st.cloud.volume[i] * 2 * strainRateSquared<D>(g, i);
  return st.solver.ranks().sum(st.settings.density * st.settings.viscosity * sum);
}
} // namespace

template <int D>
IsphSolver<D>::IsphSolver(const Registry& reg, IsphSettings<D> s, ParticleCloud<D>& cloud, Boundaries<D> boundaries,
                          const Halo<D>* halo, std::unique_ptr<DistributedPressureSolver>* pressure)
    : impl_(std::make_unique<Impl>()), s_(std::move(s)), cloud_(cloud), boundaries_(std::move(boundaries)), halo_(halo) {
  SPH_CHECK(!halo == !pressure, "a decomposed run's solver needs both the halo and the distributed pressure solve");
  SPH_CHECK(!halo || halo->owned() + halo->copies() == cloud.size(), "halo of " << (halo ? halo->owned() + halo->copies() : 0)
                                                                          << " particles for a cloud of " << cloud.size());
  impl_->state.halo = halo;
  SPH_CHECK(Index(boundaries_.modelOf.size()) == cloud_.size(), "boundary model index size");
  isFluid_.resize(size_t(cloud_.size()));
  for (size_t i = 0; i < isFluid_.size(); ++i) {
    const int m = boundaries_.modelOf[i];
    SPH_CHECK(m < int(boundaries_.models.size()), "boundary model index " << m);
    isFluid_[i] = m < 0;
  }
  SPH_CHECK(std::all_of(isFluid_.begin(), isFluid_.end(), [](char f) { return f; }) || cloud_.hasVector("boundaryPoint"),
            "wall particles without the field boundaryPoint");
  impl_->state.ppeLaplacian = reg.make<D>(s_.ppeLaplacian, OperatorKind::Laplacian, s_.ppeParameters);
  impl_->state.sameLaplacian = s_.viscousLaplacian == s_.ppeLaplacian && s_.viscousParameters == s_.ppeParameters;
  if (!impl_->state.sameLaplacian)
    impl_->state.viscousLaplacian = reg.make<D>(s_.viscousLaplacian, OperatorKind::Laplacian, s_.viscousParameters);
  impl_->state.gradient = reg.make<D>(s_.gradient, OperatorKind::Gradient);
  std::vector<Index> identity(size_t(cloud_.size()));
  std::iota(identity.begin(), identity.end(), Index(0));
  useOrder(std::move(identity));
  // wall velocities in the caller's order (time step), and the reference velocity they imply
  wallVelocity_.assign(size_t(cloud_.size()), Vec<D>::Zero());
  double wallSpeed = 0;
  for (const auto& w : impl_->state.wallPoints)
    for (size_t k = 0; k < w.size(); ++k) {
      wallVelocity_[size_t(w.particle[k])] = w.velocity[k];
      wallSpeed = std::max(wallSpeed, w.velocity[k].norm());
    }
  wallSpeed = impl_->state.ranks().max(wallSpeed);
  const ParameterValues& pv = s_.parameters;
  viscousNumber_ = pv.number("viscousNumber");
  reorderParticles_ = pv.flag("reorderParticles");
  referenceVelocity_ = pv.number("referenceVelocity") > 0 ? pv.number("referenceVelocity") : wallSpeed;
  impl_->energyBudget = pv.flag("energyBudget");
  cloud_.vector("velocity");
  cloud_.scalar("pressure");
  if (pv.flag("shifting.enabled")) cloud_.vector("shift");
  if (pv.flag("freeSurface.enabled")) cloud_.scalar(kFreeSurfaceField);
  if (!impl_->state.ppeLaplacian->rowModelNames().empty()) cloud_.scalar(kLaplacianModelField);
  impl_->state.pressureGuess = cloud_.scalar("pressure");
  // the PPE's preconditioner and Krylov solver; auto chooses by the number of particles over all ranks
  const Communicator& ranks = impl_->state.ranks();
  const Index unknowns = halo ? Index(ranks.sum((long long)halo->owned())) : cloud_.size();
  const std::string preconditioner = resolvePressurePreconditioner(pv.choice("ppe.preconditioner"), unknowns, D);
  KrylovSolver krylov = KrylovSolver::Auto;
  SPH_CHECK(parseKrylovSolver(pv.choice("ppe.solver"), krylov), "ppe.solver " << pv.choice("ppe.solver"));
  gmres_ = resolveKrylovSolver(krylov, preconditioner) == KrylovSolver::Gmres;
  if (halo) {
    if (!*pressure)
      *pressure = std::make_unique<DistributedPressureSolver>(ranks, preconditioner, gmres_, int(pv.integer("ppe.restart")));
    impl_->state.distributedPressure = pressure->get();
  } else {
    impl_->state.preconditioner = makePressurePreconditioner(preconditioner, unknowns, D);
  }
  // the step's modules: every registered one the scene needs, in their order
  // (every rank runs the same modules: a rank without walls of its own still has the walls module of the scene)
  StepScene<D> scene{s_, ranks.any(!impl_->state.walls.empty()), {}, preconditioner, gmres_, ranks.size(),
                     impl_->state.distributedPressure, &reg, referenceVelocity_};
  for (size_t j = 0; j < boundaries_.models.size(); ++j)
    scene.wallModels.push_back((j < boundaries_.names.size() ? boundaries_.names[j] : std::to_string(j)) + ": " +
                               std::to_string(ranks.sum((long long)impl_->state.wallPoints[j].size())));
  for (const auto& e : stepModules<D>())
    if (auto m = e.make(scene)) impl_->modules.emplace_back(e.name, std::move(m));
}


template <int D> IsphSolver<D>::~IsphSolver() = default;

template <int D> std::vector<std::string> IsphSolver<D>::activeModules() const {
  std::vector<std::string> m;
  if (reorderParticles_) m.push_back("cellOrder");
  for (const auto& [name, module] : impl_->modules) m.push_back(module->describe());
  return m;
}

template <int D> std::vector<std::string> IsphSolver<D>::moduleNames() const {
  std::vector<std::string> m;
  for (const auto& [name, module] : impl_->modules) m.push_back(name);
  return m;
}

template <int D> bool IsphSolver<D>::energyBudget() const { return impl_->energyBudget; }

template <int D> bool IsphSolver<D>::runs(const std::string& module) const {
  return std::any_of(impl_->modules.begin(), impl_->modules.end(), [&](const auto& m) { return m.first == module; });
}

template <int D> std::vector<std::string> IsphSolver<D>::ppeLaplacianRowModels() const {
  return impl_->state.ppeLaplacian->rowModelNames();
}

template <int D> double IsphSolver<D>::kineticEnergy() const {
  const Index own = halo_ ? halo_->owned() : cloud_.size(); // (between steps the own particles come first)
  return impl_->state.ranks().sum(
      kineticEnergyOf(cloud_.vector("velocity"), cloud_.volume, s_.density, own, [&](Index i) { return isFluid_[size_t(i)] != 0; }));
}

template <int D> StepInfo IsphSolver<D>::step() {
  StepInfo info;
  auto t = clk::now();
  auto& X = cloud_;
  const Index n = X.size();
  const double h = s_.hOverDx * s_.dx;

  // time step
  double umax = referenceVelocity_;
  const auto& velocity = X.vector("velocity");
#pragma omp parallel for schedule(static) reduction(max : umax)
  for (Index i = 0; i < n; ++i)
    umax = std::max(umax, isFluid_[size_t(i)] ? velocity.row(i).norm() : wallVelocity_[size_t(i)].norm());
  umax = impl_->state.ranks().max(umax);
  double dt = umax > 0 ? s_.cfl * h / umax : s_.dtMax;
  if (s_.viscosity > 0) dt = std::min(dt, viscousNumber_ * h * h / s_.viscosity);
  dt = std::min(dt, s_.dtMax);
  if (s_.dtFixed > 0) dt = s_.dtFixed;
  if (!(dt > 0) || !std::isfinite(dt)) throw UserError("time step is not positive and finite (dt = " + std::to_string(dt) + ")",
                                                       "set deltaT or a reference velocity");
  info.dt = dt;

  // 0. cell order: the step works on the particles sorted by cell (neighbours close in memory, PPE rows
  // banded). The order is renewed with the preconditioner (which depends on the row order), so between two
  // renewals every step uses the same order, and the order depends on the positions only (restarts repeat it).
  auto& sv = impl_->state;
  if (reorderParticles_ && sv.preconditionerAge >= s_.ppePreconditionerInterval) useOrder(cellOrder<D>(X, h));
  CellOrderScope<D> inCellOrder(X, sv.order, sv.inverseOrder);

  // 1-7: the modules, each timed under its name (sph/solver/StepModule.hpp)
  StepState<D> st{s_, sv, boundaries_, X, info};
  st.n = n;
  st.h = h;
  st.dt = dt;
  st.stepsBefore = step_;
  info.timings.add("other", since(t));
  const bool budget = impl_->energyBudget;
  bool projected = false;
  double ke = budget ? fluidKineticEnergy(st, projected) : 0;
  for (auto& [name, module] : impl_->modules) {
    if (budget && name == "viscosity") info.viscousDissipation = viscousDissipation(st) * dt;
    st.mark = clk::now();
    module->run(st);
    st.split(name);
    if (budget) { // (outside the module's time)
      projected = projected || name == "projection";
      const double after = fluidKineticEnergy(st, projected);
      info.energyChange.push_back(after - ke);
      ke = after;
    }
  }
  t = clk::now();

  time_ += dt;
  ++step_;
  info.step = step_;
  info.time = time_;
  const auto& u = X.vector("velocity");
  const auto& fluid = sv.fluid;
  double md = 0, ms = 0; // maxima: the same for any thread count
#pragma omp parallel for schedule(static) reduction(max : md, ms)
  for (Index i = 0; i < n; ++i)
    if (fluid[size_t(i)] && sv.owns(i)) { md = std::max(md, std::abs(st.divergence[i])); ms = std::max(ms, u.row(i).norm()); }
  info.maxDivergence = sv.ranks().max(md);
  info.maxSpeed = sv.ranks().max(ms);
  inCellOrder.restore();
  info.kineticEnergy = kineticEnergy();
  info.timings.add("other", since(t));
  return info;
}

template <int D> void IsphSolver<D>::useOrder(std::vector<Index> order) {
  auto& im = impl_->state;
  im.order = std::move(order);
  const size_t n = im.order.size();
  im.fluid.resize(n);
  im.walls.clear();
  im.inverseOrder.resize(n);
  for (size_t k = 0; k < n; ++k) im.inverseOrder[size_t(im.order[k])] = Index(k);
  if (halo_) { // a rank's own particles are the first in the caller's order; only they have rows and wall ties
    im.own.resize(n);
    im.rows.resize(n);
    for (size_t k = 0; k < n; ++k) im.own[k] = halo_->own(im.order[k]);
  }
  for (size_t k = 0; k < n; ++k) {
    im.fluid[k] = isFluid_[size_t(im.order[k])];
    if (halo_) im.rows[k] = im.fluid[k] && im.own[k];
    if (!im.fluid[k] && im.owns(Index(k))) im.walls.push_back(Index(k));
  }
  // Wall particles in cell order, grouped by model. The cloud is in the caller's order here (between steps).
  const size_t models = boundaries_.models.size();
  im.wallPoints.assign(models, WallPoints<D>{});
  im.wallSlots.assign(models, {});
  im.mirror.resize(im.walls.size());
  im.wallAcceleration.resize(im.walls.size());
  for (size_t k = 0; k < im.walls.size(); ++k) {
    const Index i = im.order[size_t(im.walls[k])]; // caller's index
    const int j = boundaries_.modelOf[size_t(i)];
    const Vec<D> x = cloud_.x(i), b = cloud_.vector("boundaryPoint").row(i).transpose();
    im.mirror[k] = 2 * b - x;
    auto& wp = im.wallPoints[size_t(j)];
    wp.particle.push_back(im.walls[k]);
    wp.position.push_back(x);
    wp.boundaryPoint.push_back(b);
    im.wallSlots[size_t(j)].push_back(k);
  }
  for (size_t j = 0; j < models; ++j) {
    boundaries_.models[j]->setUp(im.wallPoints[j]);
    for (size_t q = 0; q < im.wallSlots[j].size(); ++q) im.wallAcceleration[im.wallSlots[j][q]] = im.wallPoints[j].acceleration[q];
  }
  im.preconditionerAge = std::max<long>(im.preconditionerAge, s_.ppePreconditionerInterval); // rows reordered
  if (im.neighbourCandidates) im.neighbourCandidates->invalidate();
}

template <int D> typename IsphSolver<D>::CarriedState IsphSolver<D>::carriedState() const {
  return {time_, step_, impl_->state.pressureGuess, impl_->state.lastPressure, impl_->state.lastDt, impl_->state.preconditionerAge,
          impl_->state.preconditionerIterations};
}

template <int D> void IsphSolver<D>::setCarriedState(const CarriedState& st) {
  SPH_CHECK(st.pressureGuess.size() == cloud_.size(), "carried pressure guess size");
  time_ = st.time;
  step_ = st.step;
  impl_->state.pressureGuess = st.pressureGuess;
  impl_->state.lastPressure = st.lastPressure;
  impl_->state.lastDt = st.lastDt;
  // a new solver has no preconditioner of its own: the next step must set one up, unless a decomposed run's
  // distributed solve keeps one (on the same rows: see the constructor)
  const bool kept = impl_->state.distributedPressure && impl_->state.distributedPressure->ready();
  impl_->state.preconditionerAge = kept ? st.preconditionerAge : std::max<long>(st.preconditionerAge, s_.ppePreconditionerInterval);
  impl_->state.preconditionerIterations = st.preconditionerIterations;
}

template <int D> bool IsphSolver<D>::preconditionerRebuildDue() const {
  return impl_->state.preconditionerAge >= s_.ppePreconditionerInterval;
}

template class IsphSolver<2>;
template class IsphSolver<3>;

} // namespace sph