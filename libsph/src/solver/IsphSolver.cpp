// ISPH projection step (see sph/solver/IsphSolver.hpp for the method).
#include "sph/solver/IsphSolver.hpp"
#include "sph/core/InterleavedSum.hpp"
#include "sph/operators/PointInterpolation.hpp"
#include "sph/linalg/Bicgstab.hpp"
#include "sph/linalg/Gmres.hpp"
#include "sph/linalg/PressurePreconditioner.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <numeric>
#include <chrono>

namespace sph {

namespace {
using clk = std::chrono::steady_clock;
// A + c s w^T applied matrix-free (the PPE with its zero-mean constraint; see step 5). Rows in parallel, each
// summed in column order, and w.x in fixed blocks: the same bits for any thread count.
struct ConstrainedOperator {
  const PpeMatrix& A;
  const Eigen::VectorXd& w;
  const Eigen::VectorXd& s;
  double c;
  Eigen::Index rows() const { return A.rows(); }
  void apply(const Eigen::VectorXd& x, Eigen::VectorXd& y) const {
    const Index n = A.rows();
    y.resize(n);
    const double cwx = c * bicgstab_detail::dot(w, x);
    const int* outer = A.outerIndexPtr();
    const int* inner = A.innerIndexPtr();
    const double* value = A.valuePtr();
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
      y[i] = interleavedSum(outer[i], outer[i + 1], [&](int q) { return value[q] * x[inner[q]]; }) + cwx * s[i];
    }
  }
  Eigen::VectorXd operator*(const Eigen::VectorXd& x) const {
    Eigen::VectorXd y;
    apply(x, y);
    return y;
  }
};

// The PPE of step 5, assembled straight into CSR (rows in particle order, columns sorted within each row).
struct PpeSystem {
  PpeMatrix A;
  Eigen::VectorXd b, w, rowSign; // right-hand side, zero-mean weights, -1 on fluid rows and +1 on wall rows
  double fluidDiagonal = 1;      // mean fluid diagonal: the scale of the wall rows and of the constraint
};

template <class Ties, class WallRhs, class Volume>
PpeSystem assemblePpe(const Stencil& lap, const std::vector<char>& fluid, const std::vector<Index>& walls,
                      const Ties& ties, const Eigen::VectorXd& div, double rhoOverDt, WallRhs wallRhs,
                      const Volume& volume) {
  const Index n = lap.rows();
  PpeSystem sys;
  std::vector<Index> wallSlot(size_t(n), -1);
  for (size_t k = 0; k < walls.size(); ++k) wallSlot[size_t(walls[k])] = Index(k);
  // Filled in place in the matrix's own CSR arrays (no second copy at the peak of the step).
  sys.A.resize(n, n);
  int* outer = sys.A.outerIndexPtr();
  outer[0] = 0;
  for (Index i = 0; i < n; ++i) {
    const Index k = wallSlot[size_t(i)];
    const Index len = fluid[size_t(i)] ? lap.end(i) - lap.begin(i) + 1
                      : k >= 0          ? ties.offset[size_t(k) + 1] - ties.offset[size_t(k)] + 1
                                        : 1;
    outer[size_t(i) + 1] = outer[size_t(i)] + int(len);
  }
  sys.A.resizeNonZeros(outer[n]);
  int* inner = sys.A.innerIndexPtr();
  double* value = sys.A.valuePtr();
  Eigen::VectorXd diag = Eigen::VectorXd::Zero(n);
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    int q = outer[size_t(i)];
    if (fluid[size_t(i)]) { // -(Laplacian row): off-diagonal -a_ij, diagonal +sum_j a_ij, inserted in column order
      double d = 0;
      for (Index p = lap.begin(i); p < lap.end(i); ++p) d += lap.weight(0, p);
      diag[i] = d;
      bool placed = false;
      for (Index p = lap.begin(i); p < lap.end(i); ++p) {
        if (!placed && lap.neighbour(p) > i) { inner[size_t(q)] = int(i); value[size_t(q++)] = d; placed = true; }
        inner[size_t(q)] = lap.neighbour(p);
        value[size_t(q++)] = -lap.weight(0, p);
      }
      if (!placed) { inner[size_t(q)] = int(i); value[size_t(q)] = d; }
    } else { // wall tie p_w - sum psi_wk p_k (unscaled here), sorted by column
      std::vector<std::pair<int, double>> row{{int(i), 1.0}};
      const Index k = wallSlot[size_t(i)];
      if (k >= 0)
        for (Index t = ties.offset[size_t(k)]; t < ties.offset[size_t(k) + 1]; ++t)
          row.emplace_back(int(ties.source[size_t(t)]), -ties.weight[size_t(t)]);
      std::sort(row.begin(), row.end());
      for (const auto& [j, v] : row) { inner[size_t(q)] = j; value[size_t(q++)] = v; }
    }
  }
  // Serial sums: the same result for every thread count.
  double fluidDiag = 0, totalVolume = 0;
  Index nf = 0;
  sys.w = Eigen::VectorXd::Zero(n);
  sys.rowSign = Eigen::VectorXd::Ones(n);
  sys.b = Eigen::VectorXd::Zero(n);
  double meanB = 0;
  for (Index i = 0; i < n; ++i)
    if (fluid[size_t(i)]) {
      fluidDiag += std::abs(diag[i]);
      sys.w[i] = volume[i];
      totalVolume += volume[i];
      sys.rowSign[i] = -1.0;
      sys.b[i] = rhoOverDt * div[i];
      meanB += sys.b[i];
      ++nf;
    }
  fluidDiag = nf > 0 && fluidDiag > 0 ? fluidDiag / double(nf) : 1.0;
  meanB /= double(std::max<Index>(nf, 1));
  sys.w /= totalVolume > 0 ? totalVolume : 1.0;
  sys.fluidDiagonal = fluidDiag;
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) { // row by row, no sums: parallel
    if (fluid[size_t(i)]) { sys.b[i] = -(sys.b[i] - meanB); continue; } // zero-mean, negated with the row
    for (int q = outer[size_t(i)]; q < outer[size_t(i) + 1]; ++q) value[size_t(q)] *= fluidDiag;
    const Index k = wallSlot[size_t(i)];
    sys.b[i] = k >= 0 ? fluidDiag * wallRhs(size_t(k)) : 0.0;
  }
  return sys;
}

// v in the order of `order`: out[k] = v[order[k]] (gather), and back: out[order[k]] = v[k] (scatter).
Eigen::VectorXd gather(const Eigen::VectorXd& v, const std::vector<Index>& order) {
  Eigen::VectorXd out(v.size());
#pragma omp parallel for schedule(static)
  for (size_t k = 0; k < order.size(); ++k) out[Index(k)] = v[order[k]];
  return out;
}
void scatter(const Eigen::VectorXd& v, const std::vector<Index>& order, Eigen::VectorXd& out) { // into out's storage
  out.resize(v.size());
#pragma omp parallel for schedule(static)
  for (size_t k = 0; k < order.size(); ++k) out[order[k]] = v[Index(k)];
}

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

template <int D> struct IsphSolver<D>::Impl {
  std::unique_ptr<Operator<D>> ppeLaplacian, viscousLaplacian, gradient;
  bool sameLaplacian = false;
  // Cell order (see reorder in step 0): order[k] is the caller's index of the particle the step calls k.
  // fluid, walls and wallVelocity are in cell order. Identity when reordering is off.
  std::vector<Index> order, inverseOrder; // inverseOrder[order[k]] = k
  std::vector<char> fluid;
  std::vector<Index> walls;           // indices (cell order) of wall particles; k-th wall particle = wall slot k
  std::vector<Vec<D>> mirror;         // per wall slot: its mirror point 2 b - x
  std::vector<Vec<D>> wallAcceleration; // per wall slot: a(b) of its model (pressure condition)
  std::vector<WallPoints<D>> wallPoints; // per model: the wall particles it owns (cell order)
  std::vector<std::vector<size_t>> wallSlots; // per model: the wall slot of each owned particle
  Eigen::VectorXd pressureGuess;      // warm start: the last solution, extrapolated linearly in time
  Eigen::VectorXd lastPressure;       // the last PPE solution
  double lastDt = 0;
  std::unique_ptr<PressurePreconditioner> preconditioner; // refreshed every ppePreconditionerInterval steps
  long preconditionerAge = 1 << 30;
  Index lastPairCount = 0;           // the last neighbour list's pairs (its size hint for the next one)
  int preconditionerIterations = 0;  // iterations of the first solve after the last refresh
};

template <int D>
IsphSolver<D>::IsphSolver(const Registry& reg, IsphSettings<D> s, ParticleCloud<D>& cloud, Boundaries<D> boundaries)
    : impl_(std::make_unique<Impl>()), s_(std::move(s)), cloud_(cloud), boundaries_(std::move(boundaries)) {
  SPH_CHECK(Index(boundaries_.modelOf.size()) == cloud_.size(), "boundary model index size");
  isFluid_.resize(size_t(cloud_.size()));
  for (size_t i = 0; i < isFluid_.size(); ++i) {
    const int m = boundaries_.modelOf[i];
    SPH_CHECK(m < int(boundaries_.models.size()), "boundary model index " << m);
    isFluid_[i] = m < 0;
  }
  SPH_CHECK(std::all_of(isFluid_.begin(), isFluid_.end(), [](char f) { return f; }) || cloud_.hasVector("boundaryPoint"),
            "wall particles without the field boundaryPoint");
  impl_->ppeLaplacian = reg.make<D>(s_.ppeLaplacian, OperatorKind::Laplacian, s_.ppeParameters);
  impl_->sameLaplacian = s_.viscousLaplacian == s_.ppeLaplacian && s_.viscousParameters == s_.ppeParameters;
  if (!impl_->sameLaplacian)
    impl_->viscousLaplacian = reg.make<D>(s_.viscousLaplacian, OperatorKind::Laplacian, s_.viscousParameters);
  impl_->gradient = reg.make<D>(s_.gradient, OperatorKind::Gradient);
  std::vector<Index> identity(size_t(cloud_.size()));
  std::iota(identity.begin(), identity.end(), Index(0));
  useOrder(std::move(identity));
  // wall velocities in the caller's order (time step), and the reference velocity they imply
  wallVelocity_.assign(size_t(cloud_.size()), Vec<D>::Zero());
  double wallSpeed = 0;
  for (const auto& w : impl_->wallPoints)
    for (size_t k = 0; k < w.size(); ++k) {
      wallVelocity_[size_t(w.particle[k])] = w.velocity[k];
      wallSpeed = std::max(wallSpeed, w.velocity[k].norm());
    }
  if (!(s_.referenceVelocity > 0)) s_.referenceVelocity = wallSpeed;
  cloud_.vector("velocity");
  cloud_.scalar("pressure");
  if (s_.shifting) cloud_.vector("shift");
  impl_->pressureGuess = cloud_.scalar("pressure");
  impl_->preconditioner = makePressurePreconditioner(s_.ppePreconditioner, cloud_.size(), D);
  s_.ppeSolver = resolveKrylovSolver(s_.ppeSolver, impl_->preconditioner->name());
}

template <int D> IsphSolver<D>::~IsphSolver() = default;

// grad C_i = sum_j V_j [1 + R (w_ij / W(dx))^n] grad w_ij (fluid rows; step 7 of the header).
template <int D>
Eigen::Matrix<double, D, Eigen::Dynamic> IsphSolver<D>::concentrationGradient(const NeighbourList<D>& nl) const {
  const Index n = nl.size();
  const double Wdx = withKernel(s_.kernel, [&](auto tag) { return KernelEval<decltype(tag), D>(nl.h).W(s_.dx); });
  Eigen::Matrix<double, D, Eigen::Dynamic> g = Eigen::Matrix<double, D, Eigen::Dynamic>::Zero(D, n);
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    if (!impl_->fluid[size_t(i)]) continue;
    Vec<D> gC = Vec<D>::Zero();
    for (Index q = nl.begin(i); q < nl.end(i); ++q) {
      const double ratio = nl.w[q] / Wdx;
      const double rn = s_.shiftN == 4.0 ? (ratio * ratio) * (ratio * ratio) : std::pow(ratio, s_.shiftN);
      gC += cloud_.volume[nl.neighbour[size_t(q)]] * (1.0 + s_.shiftR * rn) * nl.gradW(q);
    }
    g.col(i) = gC;
  }
  return g;
}

template <int D> std::vector<std::string> IsphSolver<D>::activeModules() const {
  std::vector<std::string> m;
  if (s_.reorderParticles) m.push_back("cellOrder");
  m.push_back("neighbours");
  m.push_back("stencils(" + s_.ppeLaplacian + ", " + s_.gradient + ")");
  if (!impl_->walls.empty()) {
    std::string w = "walls(mirror ties in PPE;";
    for (size_t j = 0; j < boundaries_.models.size(); ++j)
      w += " " + (j < boundaries_.names.size() ? boundaries_.names[j] : std::to_string(j)) + ": " +
           std::to_string(impl_->wallPoints[j].size());
    m.push_back(w + ")");
  }
  m.push_back(s_.viscosity > 0 ? "predictor(viscous: " + s_.viscousLaplacian + ")" : "predictor(inviscid)");
  if (s_.bodyForce.squaredNorm() > 0) m.push_back("bodyForce");
  m.push_back(std::string("ppe(") + (usesGmres() ? "GMRES(" + std::to_string(s_.ppeRestart) + ")" : std::string("BiCGSTAB")) + "+" +
              impl_->preconditioner->name() + ")");
  m.push_back("projection");
  if (s_.shifting) m.push_back("shifting(Fickian, A=" + std::to_string(s_.shiftA) + ")");
  return m;
}

template <int D> double IsphSolver<D>::kineticEnergy() const {
  const auto& u = cloud_.vector("velocity");
  double ke = 0;
  for (Index i = 0; i < cloud_.size(); ++i)
    if (isFluid_[size_t(i)]) ke += 0.5 * s_.density * cloud_.volume[i] * u.row(i).squaredNorm();
  return ke;
}

template <int D> StepInfo IsphSolver<D>::step() {
  StepInfo info;
  auto t = clk::now();
  auto& X = cloud_;
  const Index n = X.size();
  const double h = s_.hOverDx * s_.dx, rho = s_.density;

  // time step
  double umax = s_.referenceVelocity;
  const auto& velocity = X.vector("velocity");
#pragma omp parallel for schedule(static) reduction(max : umax)
  for (Index i = 0; i < n; ++i)
    umax = std::max(umax, isFluid_[size_t(i)] ? velocity.row(i).norm() : wallVelocity_[size_t(i)].norm());
  double dt = umax > 0 ? s_.cfl * h / umax : s_.dtMax;
  if (s_.viscosity > 0) dt = std::min(dt, s_.viscousNumber * h * h / s_.viscosity);
  dt = std::min(dt, s_.dtMax);
  if (s_.dtFixed > 0) dt = s_.dtFixed;
  if (!(dt > 0) || !std::isfinite(dt)) throw UserError("time step is not positive and finite (dt = " + std::to_string(dt) + ")",
                                                       "set deltaT or a reference velocity");
  info.dt = dt;

  // 0. cell order: the step works on the particles sorted by cell (neighbours close in memory, PPE rows
  // banded). The order is renewed with the preconditioner (which depends on the row order), so between two
  // renewals every step uses the same order, and the order depends on the positions only (restarts repeat it).
  auto& im = *impl_;
  if (s_.reorderParticles && im.preconditionerAge >= s_.ppePreconditionerInterval) useOrder(cellOrder<D>(X, h));
  CellOrderScope<D> inCellOrder(X, im.order, im.inverseOrder);
  auto& u = X.vector("velocity");
  auto& p = X.scalar("pressure");
  const auto& fluid = im.fluid;
  const auto& walls = im.walls;

  // 1. neighbours and stencils
  auto nl = buildNeighbourList<D>(X, s_.domain, {s_.kernel, h, s_.backend, &fluid, im.lastPairCount}); // no wall rows
  im.lastPairCount = nl.pairCount();
  info.neighbourCount.resize(size_t(n));
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) info.neighbourCount[size_t(im.order[size_t(i)])] = int(nl.count(i));
  info.timings.neighbours = since(t);
  const Stencil lapP = impl_->ppeLaplacian->build(X, nl);
  const Stencil lapVOwn = impl_->sameLaplacian ? Stencil() : impl_->viscousLaplacian->build(X, nl);
  const Stencil& lapV = impl_->sameLaplacian ? lapP : lapVOwn;
  const Stencil grad = impl_->gradient->build(X, nl);
  info.illConditionedRows = lapP.stats.illConditioned;
  info.timings.stencils = since(t);
  // The shifting's concentration gradient (step 7) needs the pair geometry too; with it taken now, the list keeps
  // only the CSR pattern the stencils refer to, and the PPE phase does not hold r_ij, w and the grad-w factor
  // (32 B per pair in 2D, ~0.65 kB per particle).
  Eigen::Matrix<double, D, Eigen::Dynamic> gradC;
  if (s_.shifting) {
    gradC = concentrationGradient(nl);
    info.timings.shifting = since(t);
  }
  nl.releasePairGeometry();

  // 2. wall mirror ties (the mirror points are fixed: see useOrder)
  const std::vector<Vec<D>>& mirror = im.mirror;
  const auto ties = buildPointInterpolation<D>(X, s_.domain, fluid, mirror, s_.kernel, h, s_.wallInterpolationOrder);
  std::vector<Vec<D>> mirrorVelocity(walls.size()), modelIn, modelOut;
  auto extend = [&](typename ParticleCloud<D>::VectorField& v) { // each model from v(m(w))
#pragma omp parallel for schedule(static)
    for (size_t k = 0; k < walls.size(); ++k) {
      Vec<D> vm = Vec<D>::Zero();
      for (Index q = ties.offset[k]; q < ties.offset[k + 1]; ++q) vm += ties.weight[size_t(q)] * v.row(ties.source[size_t(q)]).transpose();
      mirrorVelocity[k] = vm;
    }
    for (size_t j = 0; j < boundaries_.models.size(); ++j) {
      const auto& wp = im.wallPoints[j];
      const auto& slots = im.wallSlots[j];
      modelIn.resize(wp.size());
      modelOut.resize(wp.size());
      for (size_t k = 0; k < wp.size(); ++k) modelIn[k] = mirrorVelocity[slots[k]];
      boundaries_.models[j]->extendVelocity(wp, modelIn, modelOut);
      for (size_t k = 0; k < wp.size(); ++k) v.row(wp.particle[k]) = modelOut[k].transpose();
    }
  };
  extend(u);
  info.timings.walls = since(t);

  // 3-4. predictor
  typename ParticleCloud<D>::VectorField us = u;
  if (s_.viscosity > 0) {
    for (int d = 0; d < D; ++d) {
      const Eigen::VectorXd l = lapV.apply(0, u.col(d));
#pragma omp parallel for schedule(static)
      for (Index i = 0; i < n; ++i)
        if (fluid[size_t(i)]) us(i, d) += dt * s_.viscosity * l[i];
    }
  }
  if (s_.bodyForce.squaredNorm() > 0)
    for (Index i = 0; i < n; ++i)
      if (fluid[size_t(i)]) us.row(i) += dt * s_.bodyForce.transpose();
  extend(us);
  // theta projection (step 5-6): the PPE makes w = u^n + theta (u^n+1 - u^n) divergence-free
  const double theta = s_.projectionTheta;
  const Eigen::VectorXd div = theta == 1.0 ? divergence(grad, us) : divergence(grad, u + theta * (us - u));
  info.timings.other += since(t);

  // 5. PPE: fluid rows from the Laplacian stencil, wall rows tie p_w to the mirror-point interpolation.
  // Null space. Every row sums to zero, so constants are the null space, and the matrix being non-symmetric,
  // a zero-mean right-hand side is only nearly compatible. The system is closed with the zero-mean constraint
  // as a rank-one term: (A + s w^T) p = b, w = fluid volumes / total, s = the rows' signs times their scale.
  // Its solution satisfies A p = b - lambda s with lambda = w^T p: the incompatibility is spread uniformly over
  // all equations, as a Lagrange multiplier would. (Tried and rejected: pinning one fluid particle or one wall
  // tie puts the incompatibility into one equation and wrecked the flow there; a diagonal shift turned the wall
  // ties into Robin conditions at fine resolution.) Fluid rows hold -Laplacian (positive diagonal, the sign
  // algebraic multigrid needs); wall tie rows are scaled by the mean fluid diagonal so that all rows have the
  // same magnitude.
  const PpeSystem sys = assemblePpe(lapP, fluid, walls, ties, div, rho / (theta * dt),
                                    [&](size_t k) {
                                      const Vec<D> f = s_.bodyForce - im.wallAcceleration[k];
                                      return rho * f.dot(X.x(walls[k]) - mirror[k]);
                                    },
                                    X.volume);
  const Eigen::VectorXd& b = sys.b;
  const ConstrainedOperator Ac{sys.A, sys.w, sys.rowSign, sys.fluidDiagonal};
  info.timings.ppeAssembly = since(t);
  // BiCGSTAB (sph/linalg/Bicgstab.hpp) or GMRES (Gmres.hpp) with a preconditioner (ilu0, ilut or amg, PressurePreconditioner.hpp) that is
  // reused for several steps: the particles move by a fraction of dx per step, so an earlier step's
  // preconditioner stays a good one. It is refreshed every ppePreconditionerInterval steps, or when the
  // iteration count doubles.
  // The warm start is kept in the caller's order (like the checkpointed state), and taken into cell order here.
  if (im.pressureGuess.size() != n) im.pressureGuess = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd guess = im.pressureGuess;
  // linear extrapolation in time (ppe.warmStart: extrapolated): measured 6 % fewer iterations on the Re = 100
  // cavity (12.3 -> 11.5 per step), but 40 % more products on the Re = 1000 cavity (restart segment t = 45-45.5,
  // GMRES 1e-2: 16.0 against 11.4 at theta 1, 22.3 against 13.2 at theta 0.6), whose pressure is noisier from
  // step to step
  // The mean of the last two (ppe.warmStart: average): at theta < 1 the divergence left in u^n+1 is -(1 - theta) /
  // theta that of u^n, so the pressure that removes it alternates from step to step, and the mean of two
  // consecutive solutions is closer to the next one than either (Re = 1000 restart segment, theta 0.6: 14.6
  // products per step against 16.0 from the previous pressure, and 15.2 from the one before it).
  using WarmStart = typename IsphSettings<D>::WarmStart;
  if (im.lastPressure.size() == n) {
    if (s_.ppeWarmStart == WarmStart::Extrapolated && im.lastDt > 0) // p(t+dt) ~ p + dt/dt_last (p - p_last)
      guess += (dt / im.lastDt) * (im.pressureGuess - im.lastPressure);
    else if (s_.ppeWarmStart == WarmStart::Average)
      guess = 0.5 * (im.pressureGuess + im.lastPressure);
  }
  guess = gather(guess, im.order);
  if (!guess.allFinite()) guess.setZero(); // an overflowing extrapolation must not poison the solve
  Eigen::VectorXd pn = guess;
  const double bNorm = b.norm();
  if (!std::isfinite(bNorm)) { // a non-finite right-hand side (a blown-up predictor) is a failed solve, not a zero one
    info.ppeConverged = false;
    info.ppeResidual = bNorm;
  } else if (bNorm > 0) {
    auto solveOnce = [&](Eigen::VectorXd& x) {
      const BicgstabResult r = usesGmres() ? gmres(Ac, b, x, *im.preconditioner, s_.ppeMaxIterations, s_.ppeTolerance, s_.ppeRestart)
                                           : bicgstab(Ac, b, x, *im.preconditioner, s_.ppeMaxIterations, s_.ppeTolerance);
      return std::make_pair(r.converged, r.iterations);
    };
    bool fresh = false;
    const bool scheduled = im.preconditionerAge >= s_.ppePreconditionerInterval;
    if (scheduled) { // the schedule also renews the cell order (step 0)
      im.preconditioner->compute(sys.A);
      im.preconditionerAge = 0;
      fresh = true;
    } else {
      im.preconditioner->useMatrix(sys.A);
    }
    auto [ok, iters] = solveOnce(pn);
    if (!fresh && (!ok || iters > 2 * std::max(im.preconditionerIterations, 5))) { // stale: refresh, retry
      im.preconditioner->compute(sys.A);
      im.preconditionerAge = 0;
      pn = guess;
      const auto r = solveOnce(pn);
      ok = r.first;
      iters += r.second;
      fresh = true;
    }
    im.preconditioner->releaseMatrix();
    if (fresh) im.preconditionerIterations = iters;
    ++im.preconditionerAge;
    info.ppeIterations = iters;
    info.ppeResidual = (Ac * pn - b).norm() / bNorm;
    info.ppeConverged = ok || info.ppeResidual <= 10 * s_.ppeTolerance;
  } else {
    pn.setZero();
  }
  double meanP = 0;
  Index nf = 0;
  for (Index i = 0; i < n; ++i)
    if (fluid[size_t(i)]) { meanP += pn[i]; ++nf; }
  pn.array() -= meanP / double(std::max<Index>(nf, 1));
  p = pn;
  // the two pressures swap their storage: these long-lived vectors are not reallocated at every step
  std::swap(im.lastPressure, im.pressureGuess);
  im.lastDt = dt;
  scatter(pn, im.order, im.pressureGuess);
  info.timings.ppeSolve = since(t);

  // 6. projection and move (grad p is kept for the shifting's Taylor correction: p does not change in between)
  std::array<Eigen::VectorXd, D> gp;
  for (int d = 0; d < D; ++d) {
    const Eigen::VectorXd& g = gp[size_t(d)] = grad.apply(d, p);
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i)
      if (fluid[size_t(i)]) us(i, d) -= dt / rho * g[i];
  }
  // u still holds u^n here (no copy needed): move with us = u^n+1, or with the divergence-free w for theta < 1
  if (theta == 1.0) {
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i)
      if (fluid[size_t(i)]) X.position.row(i) += dt * us.row(i);
  } else {
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i)
      if (fluid[size_t(i)]) X.position.row(i) += dt * ((1 - theta) * u.row(i) + theta * us.row(i));
  }
  u = us;
  info.timings.other += since(t);

  // 7. shifting (concentration gradient on this step's neighbour list), with the Taylor correction of u and p
  if (s_.shifting) {
    auto& shift = X.vector("shift");
    shift.setZero(n, D);
    std::vector<Eigen::VectorXd> gu(size_t(D * D));
    for (int a = 0; a < D; ++a)
      for (int c = 0; c < D; ++c) gu[size_t(a * D + c)] = grad.apply(c, u.col(a)); // d u_a / d x_c
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
      if (!fluid[size_t(i)]) continue;
      Vec<D> dr = -s_.shiftA * h * u.row(i).norm() * dt * gradC.col(i);
      const double lim = s_.maxShift * s_.dx, len = dr.norm();
      if (len > lim) dr *= lim / len;
      shift.row(i) = dr.transpose();
    }
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
      if (!fluid[size_t(i)]) continue;
      const Vec<D> dr = shift.row(i).transpose();
      for (int a = 0; a < D; ++a)
        for (int c = 0; c < D; ++c) u(i, a) += dr[c] * gu[size_t(a * D + c)][i];
      for (int c = 0; c < D; ++c) p[i] += dr[c] * gp[size_t(c)][i];
      X.position.row(i) += dr.transpose();
    }
    info.timings.shifting += since(t);
  }
  // Keep fluid particles in the box: wrap periodic directions; a particle that crossed a wall face (the mirror
  // ties give no repulsion, so this can happen near the lid corners) is reflected back inside, its normal
  // velocity set to the wall's, and the event counted.
  Index reflections = 0;
  for (int d = 0; d < D; ++d) {
    const double lo = s_.domain.lo[d], hi = s_.domain.hi[d], L = hi - lo;
#pragma omp parallel for schedule(static) reduction(+ : reflections)
    for (Index i = 0; i < n; ++i) {
      if (!fluid[size_t(i)]) continue;
      double& x = X.position(i, d);
      if (s_.domain.periodic[d]) {
        if (x < lo) x += L;
        else if (x >= hi) x -= L;
      } else if (x < lo || x > hi) {
        x = x < lo ? std::min(2 * lo - x, lo + 0.5 * s_.dx) : std::max(2 * hi - x, hi - 0.5 * s_.dx);
        u(i, d) = 0.0;
        ++reflections;
      }
    }
  }
  info.wallReflections = reflections;
  extend(u); // walls carry their no-slip extension for output and probes

  time_ += dt;
  ++step_;
  info.step = step_;
  info.time = time_;
  double md = 0, ms = 0; // maxima: the same for any thread count
#pragma omp parallel for schedule(static) reduction(max : md, ms)
  for (Index i = 0; i < n; ++i)
    if (fluid[size_t(i)]) { md = std::max(md, std::abs(div[i])); ms = std::max(ms, u.row(i).norm()); }
  info.maxDivergence = md;
  info.maxSpeed = ms;
  inCellOrder.restore();
  info.kineticEnergy = kineticEnergy();
  info.timings.other += since(t);
  return info;
}

template <int D> void IsphSolver<D>::useOrder(std::vector<Index> order) {
  auto& im = *impl_;
  im.order = std::move(order);
  const size_t n = im.order.size();
  im.fluid.resize(n);
  im.walls.clear();
  im.inverseOrder.resize(n);
  for (size_t k = 0; k < n; ++k) im.inverseOrder[size_t(im.order[k])] = Index(k);
  for (size_t k = 0; k < n; ++k) {
    im.fluid[k] = isFluid_[size_t(im.order[k])];
    if (!im.fluid[k]) im.walls.push_back(Index(k));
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
}

template <int D> typename IsphSolver<D>::CarriedState IsphSolver<D>::carriedState() const {
  return {time_, step_, impl_->pressureGuess, impl_->lastPressure, impl_->lastDt, impl_->preconditionerAge,
          impl_->preconditionerIterations};
}

template <int D> void IsphSolver<D>::setCarriedState(const CarriedState& st) {
  SPH_CHECK(st.pressureGuess.size() == cloud_.size(), "carried pressure guess size");
  time_ = st.time;
  step_ = st.step;
  impl_->pressureGuess = st.pressureGuess;
  impl_->lastPressure = st.lastPressure;
  impl_->lastDt = st.lastDt;
  // no preconditioner has been computed in this process: the next step must rebuild it
  impl_->preconditionerAge = std::max<long>(st.preconditionerAge, s_.ppePreconditionerInterval);
  impl_->preconditionerIterations = st.preconditionerIterations;
}

template <int D> bool IsphSolver<D>::preconditionerRebuildDue() const {
  return impl_->preconditionerAge >= s_.ppePreconditionerInterval;
}

template class IsphSolver<2>;
template class IsphSolver<3>;

} // namespace sph
