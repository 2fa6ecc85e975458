// ISPH projection step (see sph/solver/IsphSolver.hpp for the method).
#include "sph/solver/IsphSolver.hpp"
#include "sph/operators/PointInterpolation.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <chrono>

namespace sph {

namespace {
using clk = std::chrono::steady_clock;
// A + c 1 w^T applied matrix-free (the PPE with its zero-mean constraint; see step 5).
struct ConstrainedOperator {
  const Eigen::SparseMatrix<double, Eigen::RowMajor>& A;
  const Eigen::VectorXd& w;
  double c;
  Eigen::Index rows() const { return A.rows(); }
  Eigen::Index cols() const { return A.cols(); }
  Eigen::VectorXd operator*(const Eigen::VectorXd& x) const {
    Eigen::VectorXd y = A * x;
    y.array() += c * w.dot(x);
    return y;
  }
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
  std::vector<Index> walls;           // indices of wall particles
  Eigen::VectorXd pressureGuess;      // warm start
  using SpMat = Eigen::SparseMatrix<double, Eigen::RowMajor>;
  Eigen::IncompleteLUT<double> ilut;  // preconditioner, refreshed every ppePreconditionerInterval steps
  long ilutAge = 1 << 30;
  int ilutIterations = 0;             // iterations of the first solve after the last refresh
};

template <int D>
IsphSolver<D>::IsphSolver(const Registry& reg, IsphSettings<D> s, ParticleCloud<D>& cloud, std::vector<char> isFluid,
                          std::vector<Vec<D>> wallVelocity)
    : impl_(std::make_unique<Impl>()), s_(std::move(s)), cloud_(cloud), isFluid_(std::move(isFluid)),
      wallVelocity_(std::move(wallVelocity)) {
  SPH_CHECK(Index(isFluid_.size()) == cloud_.size(), "fluid mask size");
  SPH_CHECK(Index(wallVelocity_.size()) == cloud_.size(), "wall velocity size");
  impl_->ppeLaplacian = reg.make<D>(s_.ppeLaplacian, OperatorKind::Laplacian, s_.ppeParameters);
  impl_->sameLaplacian = s_.viscousLaplacian == s_.ppeLaplacian && s_.viscousParameters == s_.ppeParameters;
  if (!impl_->sameLaplacian)
    impl_->viscousLaplacian = reg.make<D>(s_.viscousLaplacian, OperatorKind::Laplacian, s_.viscousParameters);
  impl_->gradient = reg.make<D>(s_.gradient, OperatorKind::Gradient);
  for (Index i = 0; i < cloud_.size(); ++i)
    if (!isFluid_[size_t(i)]) impl_->walls.push_back(i);
  cloud_.vector("velocity");
  cloud_.scalar("pressure");
  if (s_.shifting) cloud_.vector("shift");
  impl_->pressureGuess = cloud_.scalar("pressure");
  impl_->ilut.setDroptol(1e-4);
  impl_->ilut.setFillfactor(3); // measured at 100x100: fill 3 cost 0.88x the time of fill 10 per step
}

template <int D> IsphSolver<D>::~IsphSolver() = default;

template <int D> std::vector<std::string> IsphSolver<D>::activeModules() const {
  std::vector<std::string> m{"neighbours", "stencils(" + s_.ppeLaplacian + ", " + s_.gradient + ")"};
  if (!impl_->walls.empty()) m.push_back("walls(mirror ties in PPE, no-slip extension)");
  m.push_back(s_.viscosity > 0 ? "predictor(viscous: " + s_.viscousLaplacian + ")" : "predictor(inviscid)");
  if (s_.bodyForce.squaredNorm() > 0) m.push_back("bodyForce");
  m.push_back("ppe(BiCGSTAB+ILUT)");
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
  auto& u = X.vector("velocity");
  auto& p = X.scalar("pressure");
  const auto& fluid = isFluid_;
  const auto& walls = impl_->walls;

  // time step
  double umax = s_.referenceVelocity;
  for (Index i = 0; i < n; ++i) umax = std::max(umax, fluid[size_t(i)] ? u.row(i).norm() : wallVelocity_[size_t(i)].norm());
  double dt = umax > 0 ? s_.cfl * h / umax : s_.dtMax;
  if (s_.viscosity > 0) dt = std::min(dt, s_.viscousNumber * h * h / s_.viscosity);
  dt = std::min(dt, s_.dtMax);
  if (s_.dtFixed > 0) dt = s_.dtFixed;
  if (!(dt > 0) || !std::isfinite(dt)) throw UserError("time step is not positive and finite (dt = " + std::to_string(dt) + ")",
                                                       "set deltaT or a reference velocity");
  info.dt = dt;

  // 1. neighbours and stencils
  const auto nl = buildNeighbourList<D>(X, s_.domain, {s_.kernel, h, s_.backend});
  info.neighbourCount.resize(size_t(n));
  for (Index i = 0; i < n; ++i) info.neighbourCount[size_t(i)] = int(nl.count(i));
  info.timings.neighbours = since(t);
  const Stencil lapP = impl_->ppeLaplacian->build(X, nl);
  const Stencil lapVOwn = impl_->sameLaplacian ? Stencil() : impl_->viscousLaplacian->build(X, nl);
  const Stencil& lapV = impl_->sameLaplacian ? lapP : lapVOwn;
  const Stencil grad = impl_->gradient->build(X, nl);
  info.illConditionedRows = lapP.stats.illConditioned;
  info.timings.stencils = since(t);

  // 2. wall mirror ties
  std::vector<Vec<D>> mirror(walls.size());
  for (size_t k = 0; k < walls.size(); ++k) {
    Vec<D> m = X.x(walls[k]);
    for (int d = 0; d < D; ++d) {
      if (s_.domain.periodic[d]) continue;
      if (m[d] < s_.domain.lo[d]) m[d] = 2 * s_.domain.lo[d] - m[d];
      else if (m[d] > s_.domain.hi[d]) m[d] = 2 * s_.domain.hi[d] - m[d];
    }
    mirror[k] = m;
  }
  const auto ties = buildPointInterpolation<D>(X, s_.domain, fluid, mirror, s_.kernel, h);
  auto extend = [&](typename ParticleCloud<D>::VectorField& v) { // no-slip: v_w = 2 U_w - v(m(w))
    for (size_t k = 0; k < walls.size(); ++k) {
      Vec<D> vm = Vec<D>::Zero();
      for (Index q = ties.offset[k]; q < ties.offset[k + 1]; ++q) vm += ties.weight[size_t(q)] * v.row(ties.source[size_t(q)]).transpose();
      v.row(walls[k]) = (2.0 * wallVelocity_[size_t(walls[k])] - vm).transpose();
    }
  };
  extend(u);
  info.timings.walls = since(t);

  // 3-4. predictor
  typename ParticleCloud<D>::VectorField us = u;
  if (s_.viscosity > 0) {
    for (int d = 0; d < D; ++d) {
      const Eigen::VectorXd l = lapV.apply(0, u.col(d));
      for (Index i = 0; i < n; ++i)
        if (fluid[size_t(i)]) us(i, d) += dt * s_.viscosity * l[i];
    }
  }
  if (s_.bodyForce.squaredNorm() > 0)
    for (Index i = 0; i < n; ++i)
      if (fluid[size_t(i)]) us.row(i) += dt * s_.bodyForce.transpose();
  extend(us);
  const Eigen::VectorXd div = divergence(grad, us);
  info.timings.other += since(t);

  // 5. PPE: fluid rows from the Laplacian stencil, wall rows tie p_w to the mirror-point interpolation
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  double meanB = 0;
  Index nf = 0;
  for (Index i = 0; i < n; ++i)
    if (fluid[size_t(i)]) { b[i] = rho / dt * div[i]; meanB += b[i]; ++nf; }
  meanB /= double(std::max<Index>(nf, 1));
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(size_t(lapP.pairs() + n + ties.source.size()));
  // Null space. Every row sums to zero, so constants are the null space, and the matrix being non-symmetric,
  // a zero-mean right-hand side is only nearly compatible. The system is closed with the zero-mean constraint
  // as a rank-one term: (A + 1 w^T) p = b, w = fluid volumes / total. Its solution satisfies
  // A p = b - lambda 1 with lambda = w^T p: the incompatibility is spread uniformly over all equations, as a
  // Lagrange multiplier would. (Tried and rejected: pinning one fluid particle or one wall tie puts the
  // incompatibility into one equation and wrecked the flow there; a diagonal shift turned the wall ties into
  // Robin conditions at fine resolution.) Wall tie rows are scaled by the mean fluid diagonal so that all rows
  // have the same magnitude.
  for (Index i = 0; i < n; ++i)
    if (fluid[size_t(i)]) b[i] -= meanB;
  lapP.appendTriplets(0, trip, fluid); // fluid rows: exactly the Laplacian stencil (= Stencil::toMatrix rows)
  for (size_t k = 0; k < walls.size(); ++k) {
    const Index w = walls[k];
    trip.emplace_back(w, w, 1.0);
    for (Index q = ties.offset[k]; q < ties.offset[k + 1]; ++q) trip.emplace_back(w, ties.source[size_t(q)], -ties.weight[size_t(q)]);
    b[w] = rho * s_.bodyForce.dot(X.x(w) - mirror[k]);
  }
  typename Impl::SpMat A(n, n);
  A.setFromTriplets(trip.begin(), trip.end());
  double fluidDiag = 0, volume = 0;
  Eigen::VectorXd w = Eigen::VectorXd::Zero(n);
  for (Index i = 0; i < n; ++i)
    if (fluid[size_t(i)]) { fluidDiag += std::abs(A.coeff(i, i)); w[i] = X.volume[i]; volume += X.volume[i]; }
  fluidDiag /= double(std::max<Index>(nf, 1));
  w /= volume > 0 ? volume : 1.0;
  for (Index k : walls) { A.row(k) *= fluidDiag; b[k] *= fluidDiag; }
  const ConstrainedOperator Ac{A, w, fluidDiag};
  info.timings.ppeAssembly = since(t);
  // BiCGSTAB (Eigen's implementation) with an ILUT preconditioner that is reused for several steps: the
  // particles move by a fraction of dx per step, so last steps' factors stay a good preconditioner. It is
  // refreshed every ppePreconditionerInterval steps, or when the iteration count doubles.
  auto& im = *impl_;
  if (im.pressureGuess.size() != n) im.pressureGuess = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd pn = im.pressureGuess;
  if (b.norm() > 0) {
    auto solveOnce = [&](Eigen::VectorXd& x) {
      Eigen::Index iters = s_.ppeMaxIterations;
      double tol = s_.ppeTolerance;
      const bool ok = Eigen::internal::bicgstab(Ac, b, x, im.ilut, iters, tol);
      return std::make_pair(ok && tol <= s_.ppeTolerance, int(iters));
    };
    bool fresh = false;
    if (im.ilutAge >= s_.ppePreconditionerInterval) {
      im.ilut.compute(A);
      im.ilutAge = 0;
      fresh = true;
    }
    auto [ok, iters] = solveOnce(pn);
    if (!fresh && (!ok || iters > 2 * std::max(im.ilutIterations, 5))) { // stale preconditioner: refresh, retry
      im.ilut.compute(A);
      im.ilutAge = 0;
      pn = im.pressureGuess;
      const auto r = solveOnce(pn);
      ok = r.first;
      iters += r.second;
      fresh = true;
    }
    if (fresh) im.ilutIterations = iters;
    ++im.ilutAge;
    info.ppeIterations = iters;
    info.ppeResidual = (Ac * pn - b).norm() / b.norm();
    info.ppeConverged = ok || info.ppeResidual <= 10 * s_.ppeTolerance;
  } else {
    pn.setZero();
  }
  double meanP = 0;
  for (Index i = 0; i < n; ++i)
    if (fluid[size_t(i)]) meanP += pn[i];
  pn.array() -= meanP / double(std::max<Index>(nf, 1));
  p = pn;
  impl_->pressureGuess = pn;
  info.timings.ppeSolve = since(t);

  // 6. projection and move
  for (int d = 0; d < D; ++d) {
    const Eigen::VectorXd g = grad.apply(d, p);
    for (Index i = 0; i < n; ++i)
      if (fluid[size_t(i)]) us(i, d) -= dt / rho * g[i];
  }
  u = us;
  for (Index i = 0; i < n; ++i)
    if (fluid[size_t(i)]) X.position.row(i) += dt * u.row(i);
  info.timings.other += since(t);

  // 7. shifting (concentration gradient on this step's neighbour list), with the Taylor correction of u and p
  if (s_.shifting) {
    auto& shift = X.vector("shift");
    shift.setZero(n, D);
    const double Wdx = [&] {
      return withKernel(s_.kernel, [&](auto tag) { return KernelEval<decltype(tag), D>(h).W(s_.dx); });
    }();
    std::vector<Eigen::VectorXd> gu(size_t(D * D));
    for (int a = 0; a < D; ++a)
      for (int c = 0; c < D; ++c) gu[size_t(a * D + c)] = grad.apply(c, u.col(a)); // d u_a / d x_c
    std::array<Eigen::VectorXd, D> gp;
    for (int c = 0; c < D; ++c) gp[size_t(c)] = grad.apply(c, p);
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
      if (!fluid[size_t(i)]) continue;
      Vec<D> gC = Vec<D>::Zero();
      for (Index q = nl.begin(i); q < nl.end(i); ++q) {
        const double ratio = nl.w[q] / Wdx;
        const double rn = s_.shiftN == 4.0 ? (ratio * ratio) * (ratio * ratio) : std::pow(ratio, s_.shiftN);
        gC += X.volume[nl.neighbour[size_t(q)]] * (1.0 + s_.shiftR * rn) * nl.gradW.col(q);
      }
      Vec<D> dr = -s_.shiftA * h * u.row(i).norm() * dt * gC;
      const double lim = s_.maxShift * s_.dx, len = dr.norm();
      if (len > lim) dr *= lim / len;
      shift.row(i) = dr.transpose();
    }
    for (Index i = 0; i < n; ++i) {
      if (!fluid[size_t(i)]) continue;
      const Vec<D> dr = shift.row(i).transpose();
      for (int a = 0; a < D; ++a)
        for (int c = 0; c < D; ++c) u(i, a) += dr[c] * gu[size_t(a * D + c)][i];
      for (int c = 0; c < D; ++c) p[i] += dr[c] * gp[size_t(c)][i];
      X.position.row(i) += dr.transpose();
    }
    info.timings.shifting = since(t);
  }
  // Keep fluid particles in the box: wrap periodic directions; a particle that crossed a wall face (the mirror
  // ties give no repulsion, so this can happen near the lid corners) is reflected back inside, its normal
  // velocity set to the wall's, and the event counted.
  for (int d = 0; d < D; ++d) {
    const double lo = s_.domain.lo[d], hi = s_.domain.hi[d], L = hi - lo;
    for (Index i = 0; i < n; ++i) {
      if (!fluid[size_t(i)]) continue;
      double& x = X.position(i, d);
      if (s_.domain.periodic[d]) {
        if (x < lo) x += L;
        else if (x >= hi) x -= L;
      } else if (x < lo || x > hi) {
        x = x < lo ? std::min(2 * lo - x, lo + 0.5 * s_.dx) : std::max(2 * hi - x, hi - 0.5 * s_.dx);
        u(i, d) = 0.0;
        ++info.wallReflections;
      }
    }
  }
  extend(u); // walls carry their no-slip extension for output and probes

  time_ += dt;
  ++step_;
  info.step = step_;
  info.time = time_;
  info.kineticEnergy = kineticEnergy();
  double md = 0, ms = 0;
  for (Index i = 0; i < n; ++i)
    if (fluid[size_t(i)]) { md = std::max(md, std::abs(div[i])); ms = std::max(ms, u.row(i).norm()); }
  info.maxDivergence = md;
  info.maxSpeed = ms;
  info.timings.other += since(t);
  return info;
}

template <int D> typename IsphSolver<D>::CarriedState IsphSolver<D>::carriedState() const {
  return {time_, step_, impl_->pressureGuess, impl_->ilutAge, impl_->ilutIterations};
}

template <int D> void IsphSolver<D>::setCarriedState(const CarriedState& st) {
  SPH_CHECK(st.pressureGuess.size() == cloud_.size(), "carried pressure guess size");
  time_ = st.time;
  step_ = st.step;
  impl_->pressureGuess = st.pressureGuess;
  impl_->ilutAge = std::max<long>(st.preconditionerAge, s_.ppePreconditionerInterval); // no factors yet: rebuild
  impl_->ilutIterations = st.preconditionerIterations;
}

template <int D> bool IsphSolver<D>::preconditionerRebuildDue() const {
  return impl_->ilutAge >= s_.ppePreconditionerInterval;
}

template class IsphSolver<2>;
template class IsphSolver<3>;

} // namespace sph
