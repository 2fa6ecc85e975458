// Step module "projection", always: the pressure Poisson equation and the projection (steps 5-6 of
// sph/solver/IsphSolver.hpp). u* (with its wall values) gives the right-hand side rho / (theta dt) div w*,
// w* = u + theta (u* - u); fluid rows take the PPE Laplacian stencil, wall rows the Neumann ties of their
// boundary-condition models; the solve is warm-started and preconditioned (SolverState keeps both between
// steps); then u = u* - (dt / rho) grad p, and the particles move with the divergence-free velocity. Timed as
// ppeAssembly, ppeSolve and projection.
#include "sph/core/InterleavedSum.hpp"
#include "sph/linalg/Bicgstab.hpp"
#include "sph/linalg/Gmres.hpp"
#include "sph/linalg/KrylovSolver.hpp"
#include "sph/linalg/PowerIteration.hpp"
#include "sph/linalg/DistributedPressureSolver.hpp"
#include "sph/solver/StepModule.hpp"

#include <algorithm>

namespace sph {

namespace {
// A + c s w^T applied matrix-free (the PPE with its zero-mean constraint; see step 5). Rows in parallel, each
// summed in column order, and w.x in fixed blocks: the same bits for any thread count.
struct ConstrainedOperator {
  const PpeMatrix& A;
  const Eigen::VectorXd& w;
  const Eigen::VectorXd& s;
  double c;
  // A decomposed run: w . x is summed over the ranks, and only the rows of own particles are computed (the
  // others' y is zero).
  const Communicator& ranks = Communicator::single();
  const std::vector<char>* own = nullptr;
  Eigen::Index rows() const { return A.rows(); }
  void apply(const Eigen::VectorXd& x, Eigen::VectorXd& y) const {
    const Index n = A.rows();
    y.resize(n);
    const double cwx = c * ranks.sum(bicgstab_detail::dot(w, x));
    const int* outer = A.outerIndexPtr();
    const int* inner = A.innerIndexPtr();
    const double* value = A.valuePtr();
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
      if (own && !(*own)[size_t(i)]) { y[i] = 0; continue; }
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
  double fluidDiagonal = 1;      // mean fluid diagonal: the scale of the wall and Dirichlet rows
  double constraint = 1;         // the zero-mean term's scale: fluidDiagonal, or 0 with Dirichlet rows (no null space)
};

// The free surface's rows (FreeSurface.cpp): p = p_s at the distance `offset` outside each surface particle along its
// normal n, p_i + offset n . grad p_i = p_s, with the gradient stencil a (offset 0: p_i = p_s at its centre);
// p_i = p_s at isolated particles.
template <int D> struct SurfaceRows {
  const FreeSurfaceLayers<D>& layers;
  const Stencil& gradient;
  // Per particle: the diagonal 1 - sum_j offset n . a_ij of its extrapolated row where that row is diagonally
  // dominant, else 0 (then p_i = p_s; a dominant row's diagonal is positive).
  std::vector<double> diagonal;
  SurfaceRows(const FreeSurfaceLayers<D>& l, const Stencil& g) : layers(l), gradient(g), diagonal(l.layer.size(), 0.0) {
    if (l.offset <= 0) return;
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < Index(l.layer.size()); ++i) {
      if (l.layer[size_t(i)] != SurfaceLayer::Surface) continue;
      double d = 1, off = 0;
      for (Index p = g.begin(i); p < g.end(i); ++p) {
        const double c = coefficient(i, p);
        d -= c;
        off += std::abs(c);
      }
      if (d >= off) diagonal[size_t(i)] = d;
    }
  }
  bool extrapolates(Index i) const { return !diagonal.empty() && diagonal[size_t(i)] > 0; } // (empty: no free surface)
  // offset n . a_ij of pair p of row i
  double coefficient(Index i, Index p) const {
    double v = 0;
    for (int k = 0; k < D; ++k) v += layers.normal(k, i) * gradient.weight(k, p);
    return layers.offset * v;
  }
};

// Rows of the PPE: fluid rows hold the Laplacian stencil, except the free surface's Dirichlet rows (`surface`; no
// layers without a free surface); wall rows hold their mirror ties.
// In a decomposed run (st.solver.halo) the sums that scale the system (mean diagonal, total volume, mean of b) are
// over the own rows of every rank: counted(i) is true for this rank's own rows, sumAll sums over the ranks.
template <int D, class Ties, class WallRhs, class Volume, class Counted, class SumAll>
PpeSystem assemblePpe(const Stencil& lap, const std::vector<char>& fluid, const std::vector<Index>& walls,
                      const Ties& ties, const Eigen::VectorXd& div, double rhoOverDt, WallRhs wallRhs,
                      const Volume& volume, const SurfaceRows<D>& surface, Counted counted, SumAll sumAll) {
  const Index n = lap.rows();
  PpeSystem sys;
  auto laplacianRow = [&](Index i) { return fluid[size_t(i)] && !surface.layers.dirichlet(i); };
  const Stencil& grad = surface.gradient;
  std::vector<Index> wallSlot(size_t(n), -1);
  for (size_t k = 0; k < walls.size(); ++k) wallSlot[size_t(walls[k])] = Index(k);
  // Filled in place in the matrix's own CSR arrays (no second copy at the peak of the step).
  sys.A.resize(n, n);
  int* outer = sys.A.outerIndexPtr();
  outer[0] = 0;
  for (Index i = 0; i < n; ++i) {
    const Index k = wallSlot[size_t(i)];
    const Index len = laplacianRow(i)          ? lap.end(i) - lap.begin(i) + 1
                      : surface.extrapolates(i) ? grad.end(i) - grad.begin(i) + 1
                      : k >= 0                  ? ties.offset[size_t(k) + 1] - ties.offset[size_t(k)] + 1
                                                : 1;
    outer[size_t(i) + 1] = outer[size_t(i)] + int(len);
  }
  sys.A.resizeNonZeros(outer[n]);
  int* inner = sys.A.innerIndexPtr();
  double* value = sys.A.valuePtr();
  Eigen::VectorXd diag = Eigen::VectorXd::Zero(n);
  // Row i of a stencil s, entry c_p = coefficient(p) per pair: off-diagonal c_p, diagonal d, in column order.
  auto stencilRow = [&](const Stencil& s, Index i, int q, auto coefficient, double d) {
    bool placed = false;
    for (Index p = s.begin(i); p < s.end(i); ++p) {
      if (!placed && s.neighbour(p) > i) { inner[size_t(q)] = int(i); value[size_t(q++)] = d; placed = true; }
      inner[size_t(q)] = s.neighbour(p);
      value[size_t(q++)] = coefficient(p);
    }
    if (!placed) { inner[size_t(q)] = int(i); value[size_t(q)] = d; }
  };
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    int q = outer[size_t(i)];
    if (laplacianRow(i)) { // -(Laplacian row): off-diagonal -a_ij, diagonal +sum_j a_ij
      double d = 0;
      for (Index p = lap.begin(i); p < lap.end(i); ++p) d += lap.weight(0, p);
      diag[i] = d;
      stencilRow(lap, i, q, [&](Index p) { return -lap.weight(0, p); }, d);
    } else if (surface.extrapolates(i)) { // p_i + offset sum_j (n . a_ij) (p_j - p_i) (unscaled here)
      stencilRow(grad, i, q, [&](Index p) { return surface.coefficient(i, p); }, surface.diagonal[size_t(i)]);
    } else if (fluid[size_t(i)]) { // Dirichlet row p_i (unscaled here): surface, spray
      inner[size_t(q)] = int(i);
      value[size_t(q)] = 1.0;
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
    if (laplacianRow(i) && counted(i)) {
      fluidDiag += std::abs(diag[i]);
      sys.w[i] = volume[i];
      totalVolume += volume[i];
      sys.rowSign[i] = -1.0;
      sys.b[i] = rhoOverDt * div[i];
      meanB += sys.b[i];
      ++nf;
    }
  fluidDiag = sumAll(fluidDiag), totalVolume = sumAll(totalVolume), meanB = sumAll(meanB);
  nf = Index(sumAll(double(nf)));
  fluidDiag = nf > 0 && fluidDiag > 0 ? fluidDiag / double(nf) : 1.0;
  const bool nullSpace = surface.layers.empty(); // Dirichlet rows fix the constant
  meanB = nullSpace ? meanB / double(std::max<Index>(nf, 1)) : 0.0;
  sys.w /= totalVolume > 0 ? totalVolume : 1.0;
  sys.fluidDiagonal = fluidDiag;
  sys.constraint = nullSpace ? fluidDiag : 0.0;
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) { // row by row, no sums: parallel
    if (laplacianRow(i)) { sys.b[i] = -(sys.b[i] - meanB); continue; } // zero-mean, negated with the row
    for (int q = outer[size_t(i)]; q < outer[size_t(i) + 1]; ++q) value[size_t(q)] *= fluidDiag;
    const Index k = wallSlot[size_t(i)];
    sys.b[i] = fluid[size_t(i)] ? fluidDiag * surface.layers.pressure : k >= 0 ? fluidDiag * wallRhs(size_t(k)) : 0.0;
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

} // namespace

// The system of one rank of a decomposed run solved as one distributed system
// (sph/linalg/DistributedPressureSolver.hpp): the own rows, each numbered by its particle's place in the caller's
// order (the own particles come first there) after the rows of the lower ranks, so that the numbers stay while
// the particles keep their ranks and the preconditioner's set-up can be reused. The product is the rows' own
// (Ac, with w . x summed over the ranks) after the copies took their owners' values of x. The rows (a column of a
// copy takes its owner's number) go to the preconditioner when it is set up (refresh) or smooths with them. x: the guess on
// entry, the solution on the own rows on return (the copies' rows are the caller's to exchange).
template <int D>
DistributedSolveResult solveAcrossRanks(const StepState<D>& st, const PpeSystem& sys, const ConstrainedOperator& Ac,
                                        Eigen::VectorXd& x, double tolerance, int maxIterations, bool refresh) {
  const auto& sv = st.solver;
  const Communicator& comm = sv.ranks();
  const Index n = st.n, m = sv.halo->owned();
  const auto counts = comm.allGather((long long)m);
  long long first = 0, total = 0;
  for (int q = 0; q < comm.size(); ++q) {
    if (q < comm.rank()) first += counts[size_t(q)];
    total += counts[size_t(q)];
  }
  // the own particle of caller's index c < m is row first + c, in cell order sv.inverseOrder[c]
  Eigen::VectorXd b(m), guess(m);
  for (Index c = 0; c < m; ++c) b[c] = sys.b[sv.inverseOrder[size_t(c)]], guess[c] = x[sv.inverseOrder[size_t(c)]];
  Eigen::VectorXd xk = Eigen::VectorXd::Zero(n), yk(n);
  auto product = [&](const double* xs, double* ys) {
    for (Index c = 0; c < m; ++c) xk[sv.inverseOrder[size_t(c)]] = xs[c];
    st.exchange(xk);
    Ac.apply(xk, yk);
    for (Index c = 0; c < m; ++c) ys[c] = yk[sv.inverseOrder[size_t(c)]];
  };
  DistributedRows rows;
  const bool withRows = refresh || sv.distributedPressure->needsRows();
  if (withRows) {
    rows.first = first, rows.total = total;
    Eigen::VectorXd number = Eigen::VectorXd::Constant(n, -1.0);
    for (Index c = 0; c < m; ++c) number[sv.inverseOrder[size_t(c)]] = double(first + c);
    st.exchange(number);
    const int* outer = sys.A.outerIndexPtr();
    const int* inner = sys.A.innerIndexPtr();
    const double* value = sys.A.valuePtr();
    rows.outer.assign(1, 0);
    for (Index k = 0; k < n; ++k) { // (cell order: the block preconditioners' rows in the one-rank order)
      if (!sv.owns(k)) continue;
      rows.row.push_back((long long)number[k]);
      for (int q = outer[k]; q < outer[k + 1]; ++q) {
        const double column = number[inner[q]];
        SPH_CHECK(column >= 0, "decomposed run: the row of particle " << k << " reaches beyond this rank's copies (halo too shallow)");
        rows.column.push_back((long long)column);
        rows.value.push_back(value[q]);
      }
      rows.outer.push_back(int(rows.column.size()));
    }
  }
  const DistributedSolveResult result =
      sv.distributedPressure->solve(product, first, total, b, guess, tolerance, maxIterations, withRows ? &rows : nullptr, refresh);
  for (Index c = 0; c < m; ++c) x[sv.inverseOrder[size_t(c)]] = guess[c];
  return result;
}

// The pressure solve's controls (ppe) and the projection's theta.
SPH_PARAMETERS(kSolverSection,
               ParameterGroup("ppe", "pressure Poisson equation solver", 500)
                   .number("tolerance", 1e-8, "relative residual of the pressure solve", ParameterRange().greaterThan(0))
                   .integer("maxIterations", 2000,
                            "iteration limit of the pressure solve (gmres counts products with the matrix)",
                            ParameterRange().greaterThan(0))
                   .choice("solver", "auto", krylovSolverNames(),
                           "Krylov solver: bicgstab (least memory), gmres (restarted, flexible; fewer products with "
                           "the matrix at a loose tolerance, 16 bytes per unknown and inner iteration more), or auto: "
                           "gmres with the amg preconditioner (one V-cycle per iteration instead of two), bicgstab "
                           "with the others")
                   .integer("restart", 30, "gmres: inner iterations before a restart", ParameterRange().greaterThan(0))
                   .choice("warmStart", "extrapolated", {"extrapolated", "previous", "average"},
                           "initial guess: the last two pressures extrapolated linearly in time (suits a pressure "
                           "that changes smoothly), the previous pressure, or the mean of the last two (suits "
                           "projectionTheta < 1, where the pressure alternates from step to step)")
                   .choice("preconditioner", "auto", pressurePreconditionerNames(),
                           "ilu0 (zero-fill incomplete LU, the cheapest set-up), ilut (Eigen IncompleteLUT), amg "
                           "(algebraic multigrid on hypre BoomerAMG's hierarchy, libsph's threaded V-cycle: flat "
                           "iteration counts at large N), amgStandard (amg without aggressive coarsening: a larger "
                           "hierarchy), twoLevel (ilu0 plus a coarse correction on aggregates of "
                           "~25 rows, solved by sparse LU), or auto (ilu0 up to 20000 particles in 2D and 200000 in "
                           "3D, amg above)")
                   .integer("monitorInterval", 0,
                            "every this many steps, the step multiplier lambda of the projection's divergence map "
                            "(the largest |lambda| of I - M / theta, M = D ext(-G L^-1), by power iteration; stable "
                            "while |lambda| <= 1, i.e. every eigenvalue of M in [0, 2 theta]) goes to "
                            "postProcessing/projectionMonitor.csv with the particle where its mode peaks (0: never; "
                            "each costs about 30 pressure solves)",
                            ParameterRange().atLeast(0)));
SPH_PARAMETERS(kSolverSection,
               ParameterGroup("", "projection", 500)
                   .number("projectionTheta", 1.0,
                           "the PPE makes u^n + theta (u^n+1 - u^n) divergence-free and the particles move with that "
                           "velocity; 1 is the classical projection (first order, damps the flow by ~ (dt/2) "
                           "|grad p|^2), 0.5 conserves energy but leaves divergence errors undamped",
                           ParameterRange().atLeast(0.5).atMost(1)));

template <int D> class PressureProjection : public StepModule<D> {
public:
  enum class WarmStart { Extrapolated, Previous, Average };
  explicit PressureProjection(const StepScene<D>& scene) {
    const ParameterValues& p = scene.settings.parameters;
    tolerance_ = p.number("ppe.tolerance");
    maxIterations_ = int(p.integer("ppe.maxIterations"));
    restart_ = int(p.integer("ppe.restart"));
    const std::string& w = p.choice("ppe.warmStart");
    warmStart_ = w == "previous" ? WarmStart::Previous : w == "average" ? WarmStart::Average : WarmStart::Extrapolated;
    theta_ = p.number("projectionTheta");
    monitorInterval_ = p.integer("ppe.monitorInterval");
    if (monitorInterval_ > 0 && scene.distributedPressure)
      throw UserError(p.location("ppe.monitorInterval"), "ppe.monitorInterval: the projection monitor runs on one rank only",
                      "run the case without mpirun to monitor it, or set ppe.monitorInterval: 0");
    gmres_ = scene.gmres;
    text_ = scene.distributedPressure
                ? "ppe(" + scene.distributedPressure->describe() + ", " + std::to_string(scene.ranks) + " ranks), projection"
                : std::string("ppe(") + (gmres_ ? "GMRES(" + std::to_string(restart_) + ")" : std::string("BiCGSTAB")) + "+" +
                      scene.preconditioner + "), projection";
  }
  static std::unique_ptr<StepModule<D>> create(const StepScene<D>& scene) { return std::make_unique<PressureProjection>(scene); }
  std::string describe() const override { return text_; }
  void run(StepState<D>& st) override;

private:
  void monitor(StepState<D>& st, double theta) const;
  std::string text_;
  double tolerance_ = 0, theta_ = 1;
  int maxIterations_ = 0, restart_ = 0;
  long monitorInterval_ = 0;
  WarmStart warmStart_ = WarmStart::Extrapolated;
  bool gmres_ = false;
};

template <int D> void PressureProjection<D>::run(StepState<D>& st) {
  const auto& s_ = st.settings;
  auto& im = st.solver;
  auto& info = st.info;
  auto& X = st.cloud;
  const Index n = st.n;
  const double dt = st.dt, rho = s_.density;
  const auto& fluid = im.fluid;
  const auto& walls = im.walls;
  const auto& mirror = im.mirror;
  const auto& ties = st.ties;
  const Stencil& lapP = st.ppeLaplacian;
  const Stencil& grad = st.gradient;
  auto& u = X.vector("velocity");
  auto& p = X.scalar("pressure");
  auto& us = st.predictedVelocity();
  st.neighbours.releasePairGeometry(); // the PPE phase does not hold r_ij, w and the grad-w factor
  // Wall values of u*: the boundary-condition extension of u* - dt g, plus dt g. The body force's increment is
  // uniform and divergence-free, and the wall ties' dp/dn = rho g . n balances it at the wall; reflected with the
  // velocity, it would put a divergence of 2 dt |g . n| / (2 d) into the fluid next to a wall normal to g (the
  // still tank's pressure came out twice the hydrostatic one).
  const Vec<D> gdt = dt * s_.bodyForce;
  const bool bodyForceAtWalls = gdt.squaredNorm() > 0 && !walls.empty();
  st.exchange(us); // a decomposed run: the copies' u* from their owners (the wall extension reads the fluid's)
  if (bodyForceAtWalls)
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i)
      if (fluid[size_t(i)]) us.row(i) -= gdt.transpose();
  st.extendToWalls(us);
  if (bodyForceAtWalls)
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) us.row(i) += gdt.transpose();
  st.exchange(us); // ... and the copies' wall values
  // theta projection (step 5-6): the PPE makes w = u^n + theta (u^n+1 - u^n) divergence-free
  const double theta = st.fullProjection ? 1.0 : theta_;
  Eigen::VectorXd div = theta == 1.0 ? divergence(grad, us) : divergence(grad, u + theta * (us - u));
  if (st.targetDivergence.size() == n) div -= st.targetDivergence; // density relaxation: div w = its target
  st.split("projection"); // (the divergence)

  // 5. PPE: fluid rows from the Laplacian stencil, wall rows tie p_w to the mirror-point interpolation.
  // Null space. Every row sums to zero, so constants are the null space, and the matrix being non-symmetric,
  // a zero-mean right-hand side is only nearly compatible. The system is closed with the zero-mean constraint
  // as a rank-one term: (A + s w^T) p = b, w = fluid volumes / total, s = the rows' signs times their scale.
  // Its solution satisfies A p = b - lambda s with lambda = w^T p: the incompatibility is spread uniformly over
  // all equations, as a Lagrange multiplier would (pinning one row would put all of it into that equation, and a
  // diagonal shift would turn the wall ties into Robin conditions). Fluid rows hold -Laplacian (positive diagonal, the sign
  // algebraic multigrid needs); wall tie rows are scaled by the mean fluid diagonal so that all rows have the
  // same magnitude.
  const PpeSystem sys = assemblePpe(lapP, fluid, walls, ties, div, rho / (theta * dt),
                                    [&](size_t k) {
                                      const Vec<D> f = s_.bodyForce - im.wallAcceleration[k];
                                      return rho * f.dot(X.x(walls[k]) - mirror[k]);
                                    },
                                    X.volume, SurfaceRows<D>(st.surface, grad), [&](Index i) { return im.owns(i); },
                                    [&](double v) { return st.sumOverRanks(v); });
  const Eigen::VectorXd& b = sys.b;
  const ConstrainedOperator Ac{sys.A, sys.w, sys.rowSign, sys.constraint, im.ranks(), im.halo ? &im.own : nullptr};
  st.split("ppeAssembly");
  // The warm start is kept in the caller's order (like the checkpointed state), and taken into cell order here.
  if (im.pressureGuess.size() != n) im.pressureGuess = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd guess = im.pressureGuess;
  // ppe.warmStart: extrapolated, p + dt/dt_last (p - p_last), suits a pressure that changes smoothly in time;
  // average, the mean of the last two, suits theta < 1, where the divergence left in u^n+1 is -(1 - theta) / theta
  // that of u^n, so the pressure that removes it alternates from step to step and the mean of two consecutive
  // solutions is closer to the next one than either (the iteration counts: docs/results/performance.md).
  if (im.lastPressure.size() == n) {
    if (warmStart_ == WarmStart::Extrapolated && im.lastDt > 0) // p(t+dt) ~ p + dt/dt_last (p - p_last)
      guess += (dt / im.lastDt) * (im.pressureGuess - im.lastPressure);
    else if (warmStart_ == WarmStart::Average)
      guess = 0.5 * (im.pressureGuess + im.lastPressure);
  }
  guess = gather(guess, im.order);
  if (!guess.allFinite()) guess.setZero(); // an overflowing extrapolation must not poison the solve
  Eigen::VectorXd pn = guess;
  const double bNorm = std::sqrt(st.sumOverRanks(b.squaredNorm())); // (over the ranks: every rank takes one branch)
  if (!std::isfinite(bNorm)) { // a non-finite right-hand side (a blown-up predictor) is a failed solve, not a zero one
    info.ppeConverged = false;
    info.ppeResidual = bNorm;
  } else if (bNorm > 0) {
    // BiCGSTAB (sph/linalg/Bicgstab.hpp) or GMRES (Gmres.hpp) with a preconditioner (ilu0, ilut or amg,
    // PressurePreconditioner.hpp), or on several ranks hypre's (DistributedPressureSolver.hpp), whose set-up is
    // reused for several steps: the particles move by a fraction of dx per step, so an earlier step's
    // preconditioner stays a good one. It is refreshed every ppePreconditionerInterval steps, when the
    // iteration count doubles, or on several ranks when particles changed ranks (the rows were renumbered).
    struct Outcome {
      bool converged;
      int iterations;
      double residual; // (< 0: not measured by the solve)
    };
    auto solveOnce = [&](Eigen::VectorXd& x, bool refresh) -> Outcome {
      if (im.halo) {
        const auto r = solveAcrossRanks(st, sys, Ac, x, tolerance_, maxIterations_, refresh);
        return {r.converged || r.residual <= 10 * tolerance_, r.iterations, r.residual};
      }
      if (refresh) im.preconditioner->compute(sys.A);
      else im.preconditioner->useMatrix(sys.A);
      const BicgstabResult r = gmres_ ? gmres(Ac, b, x, *im.preconditioner, maxIterations_, tolerance_, restart_)
                                      : bicgstab(Ac, b, x, *im.preconditioner, maxIterations_, tolerance_);
      return {r.converged, r.iterations, -1.0};
    };
    // the schedule also renews the cell order (step 0)
    bool fresh = im.preconditionerAge >= s_.ppePreconditionerInterval || (im.halo && !im.distributedPressure->ready());
    Outcome o = solveOnce(pn, fresh);
    int iters = o.iterations;
    if (!fresh && (!o.converged || iters > 2 * std::max(im.preconditionerIterations, 5))) { // stale: refresh, retry
      pn = guess;
      o = solveOnce(pn, true);
      iters += o.iterations;
      fresh = true;
    }
    if (fresh) im.preconditionerAge = 0, im.preconditionerIterations = iters;
    if (!im.halo) im.preconditioner->releaseMatrix();
    ++im.preconditionerAge;
    info.ppeIterations = iters;
    info.ppeResidual = o.residual >= 0 ? o.residual : (Ac * pn - b).norm() / bNorm;
    info.ppeConverged = o.converged || info.ppeResidual <= 10 * tolerance_;
  } else {
    pn.setZero();
  }
  if (st.surface.empty()) { // a pressure known up to a constant: zero fluid mean
    double meanP = 0;
    Index nf = 0;
    for (Index i = 0; i < n; ++i)
      if (fluid[size_t(i)] && im.owns(i)) { meanP += pn[i]; ++nf; }
    meanP = st.sumOverRanks(meanP);
    nf = Index(st.sumOverRanks(double(nf)));
    pn.array() -= meanP / double(std::max<Index>(nf, 1));
  }
  st.exchange(pn); // a decomposed run: the copies' pressure from their owners
  p = pn;
  // the two pressures swap their storage: these long-lived vectors are not reallocated at every step
  std::swap(im.lastPressure, im.pressureGuess);
  im.lastDt = dt;
  scatter(pn, im.order, im.pressureGuess);
  st.split("ppeSolve");
  if (monitorInterval_ > 0 && st.stepsBefore % monitorInterval_ == 0) {
    monitor(st, theta);
    st.split("projectionMonitor");
  }

  // 6. projection and move (grad p is kept for the shifting's Taylor correction: p does not change in between)
  std::array<Eigen::VectorXd, D> gp;
  const auto& fs = st.surface;
  const bool repel = !fs.empty() && fs.repulsion > 0; // the surface layers' repulsion (FreeSurface.cpp)
  for (int d = 0; d < D; ++d) {
    const Eigen::VectorXd& g = gp[size_t(d)] = grad.apply(d, p);
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
      if (!fluid[size_t(i)]) continue;
      double gi = g[i];
      if (repel && (fs.layer[size_t(i)] == SurfaceLayer::Near || fs.layer[size_t(i)] == SurfaceLayer::Surface))
        gi += fs.repulsion * std::max(p[i] - fs.pressure, 0.0) * fs.kernelGradient(d, i);
      us(i, d) -= dt / rho * gi;
    }
  }
  // u still holds u^n here (no copy needed): move with the divergence-free w = (1 - theta) u^n + theta u^n+1, less
  // the part st.moved dt u^n made before the operators were built (the midpoint time scheme). (At theta = 1 and
  // moved = 0 the u^n term is an exact zero: the same positions as moving with u^n+1 alone.)
  const double cn = 1 - theta - st.moved;
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i)
    if (fluid[size_t(i)]) X.position.row(i) += dt * (cn * u.row(i) + theta * us.row(i));
  u = us;
  st.exchange(u); // a decomposed run: the copies' u^n+1 (shifting's Taylor correction reads it)
  st.divergence = div;
  st.pressureGradient = std::move(gp);
}

// The projection's divergence map. With this step's operators, a divergence v of the moving velocity w* gives
// the pressure L p = v (the PPE's fluid rows, wall rows tied homogeneously), the correction -G p at the fluid
// particles, its extension into the walls (the boundary-condition models' linear part: ext(-G p) - ext(0)) and
// the divergence M v = D(that). The step leaves the divergence
//   D w^n+1 = (I - M) D w*,   D u^n+1 = (I - M / theta) D u^n + dt (I - M) D f
// (f: the predictor's acceleration), so the projection damps the divergence only while every eigenvalue mu of M
// lies in [0, 2 theta]. M = I for an exact projection (L = D G); an approximate one (L, G, D and the wall ties
// built separately, as here) has mu ~ 1 for smooth modes, and a mode localised at a particle with a poor stencil
// or an extrapolating wall tie can leave that window: its divergence then alternates in sign and grows by
// |1 - mu / theta| per step. The multiplier of largest modulus, lambda, is found by power iteration on
// I - M / theta. The solves use their own ilu0 preconditioner, so a monitored run takes the unmonitored run's steps.
template <int D> void PressureProjection<D>::monitor(StepState<D>& st, double theta) const {
  const auto& im = st.solver;
  const Index n = st.n;
  const auto& fluid = im.fluid;
  const auto& grad = st.gradient;
  auto pre = makeIluZeroPreconditioner();
  using Field = typename ParticleCloud<D>::VectorField;
  Field atRest = Field::Zero(n, D); // the extension's affine part: the walls' own velocities
  st.extendToWalls(atRest);
  bool factored = false; // the matrix depends on the geometry only: one factorisation serves every product
  auto mapM = [&](const Eigen::VectorXd& v) {
    const PpeSystem sys = assemblePpe(st.ppeLaplacian, fluid, im.walls, st.ties, v, 1.0, [](size_t) { return 0.0; },
                                      st.cloud.volume, SurfaceRows<D>(st.surface, grad), [](Index) { return true; },
                                      [](double q) { return q; });
    if (!factored) {
      pre->compute(sys.A);
      factored = true;
    }
    const ConstrainedOperator A{sys.A, sys.w, sys.rowSign, sys.constraint};
    Eigen::VectorXd p = Eigen::VectorXd::Zero(n);
    gmres(A, sys.b, p, *pre, 4000, 1e-10, 50);
    Field correction = Field::Zero(n, D);
    for (int d = 0; d < D; ++d) {
      const Eigen::VectorXd g = grad.apply(d, p);
      for (Index i = 0; i < n; ++i)
        if (fluid[size_t(i)]) correction(i, d) = -g[i];
    }
    st.extendToWalls(correction);
    correction -= atRest;
    return Eigen::VectorXd(divergence(grad, correction));
  };
  // The PPE's fluid rows hold -Laplacian (assemblePpe), so the map's sign is taken from a smooth field, for which
  // M ~ I.
  const Vec<D> k = Vec<D>::Constant(3.0 / (st.h * 100.0));
  auto fluidZeroMean = [&](Eigen::VectorXd& v) {
    double sum = 0, count = 0;
    for (Index i = 0; i < n; ++i)
      if (fluid[size_t(i)]) sum += v[i], ++count;
      else v[i] = 0;
    for (Index i = 0; i < n; ++i)
      if (fluid[size_t(i)]) v[i] -= sum / std::max(count, 1.0);
  };
  Eigen::VectorXd smooth(n);
  for (Index i = 0; i < n; ++i) smooth[i] = std::cos(k.dot(st.cloud.x(i)));
  fluidZeroMean(smooth);
  const double sign = smooth.dot(mapM(smooth)) >= 0 ? 1.0 : -1.0;
  const DominantEigen e = powerIteration(
      n, [&](const Eigen::VectorXd& v) { return Eigen::VectorXd(v - sign * mapM(v) / theta); }, fluidZeroMean, 30);
  auto& out = st.info.projectionMonitor;
  out.multiplier = e.value;
  out.mu = theta * (1 - e.value);
  Index peak = 0;
  if (e.vector.size() == n) e.vector.cwiseAbs().maxCoeff(&peak);
  out.peak = {0, 0, 0};
  for (int d = 0; d < D; ++d) out.peak[size_t(d)] = st.cloud.x(peak)[d];
  out.measured = true;
}

SPH_STEP_MODULE(PressureProjection, "projection", 500, "the pressure Poisson equation, its solve, the projection and the move");

} // namespace sph
