// Step modules of Fickian particle shifting (Lind et al. 2012; Skillen et al. 2013), in scenes with shifting on:
//  "shiftingGradient" at 250: the concentration gradient while the neighbour list still holds the pair geometry,
//      grad C_i = sum_j V_j [1 + R (w_ij / W(dx))^n] grad w_ij   (fluid rows);
//  "shifting" at 600: the shift dr_i = -A h |u_i| dt grad C_i (speed: particle; speed: reference takes U_ref for
//      |u_i|, Sun et al. 2017), limited to maxShift dx, and the Taylor correction of
//      the moved particle's values, u_i += dr_i . grad u_i, p_i += dr_i . grad p_i (correction: linear), or with the
//      second-order term as well, u_i += dr_i . grad u_i + 1/2 dr_i . H(u)_i dr_i (correction: quadratic; H from
//      FULL_INVERSE2_HESSIAN, every second derivative of the Taylor system, so the moved value is exact for
//      quadratic fields and the O(|dr|^2) remainder of the linear form is gone). At a free surface the shift of
//      the surface and the layer below has its normal component removed, dr -= (dr . n) n (Lind et al. 2012), so
//      the surface stays sharp and shifting does not push particles out of it; isolated particles are not shifted.
//      limiter: bounded keeps each component of the corrected velocity within the range of the data around the
//      particle, min / max over its own value, its fluid neighbours' and the surface velocities U(b) of its wall
//      neighbours (the bound of Barth & Jespersen, AIAA 89-0366, 1989, on the reconstruction). Where the velocity is
//      smooth the correction interpolates inside that range and the bound does not act; at a lid corner, where
//      the extended velocity jumps from 2 U - u (the lid's wall particles) to -u (the side wall's) within one dx,
//      dr . grad u is O(|dr| U / dx), and unbounded it drove the Re = 10 000 cavity's corner particles to 5 U.
#include "sph/solver/StepModule.hpp"

#include "sph/core/Names.hpp"
#include "sph/operators/VelocityGradient.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace sph {

SPH_PARAMETERS(kSolverSection,
               ParameterGroup("shifting", "particle shifting", 600)
                   .flag("enabled", true, "Fickian particle shifting on/off")
                   .number("A", 2.0, "diffusion coefficient D = A h |u| dt", ParameterRange().greaterThan(0))
                   .number("R", 0.2, "tensile-instability term R (w/W(dx))^n", ParameterRange().atLeast(0))
                   .number("n", 4.0, "exponent of the tensile-instability term", ParameterRange().greaterThan(0))
                   .number("maxShift", 0.1, "largest shift per step, in units of dx", ParameterRange().greaterThan(0))
                   .choice("speed", "particle", {"particle", "reference", "strain"},
                           "the speed in D = A h |u| dt: the particle's own (Skillen et al. 2013), referenceVelocity "
                           "(U_ref, as in the delta+-SPH shift of Sun et al. 2017), which also shifts slow particles, "
                           "e.g. those at a corner's stagnation point, or strain, h |S| (|S| = sqrt(2 S:S), the strain "
                           "rate that pulls neighbours apart), so that the shift's rate D / h^2 = A |S| follows the "
                           "rate at which the flow disorders the particles, up to diffusionLimit")
                   .number("diffusionLimit", 0.4,
                           "speed: strain only: the largest diffusion number D dt / h^2 of the shift's explicit step "
                           "(at a lid corner |S| is singular); above about 0.4 the shift itself disorders the particles",
                           ParameterRange().greaterThan(0))
                   .choice("correction", "linear", {"linear", "quadratic"},
                           "Taylor correction of the shifted particle's velocity and pressure: linear, dr . grad, or "
                           "quadratic, dr . grad + 1/2 dr . H dr with the Hessian of FULL_INVERSE2_HESSIAN (exact for "
                           "quadratic fields; one more stencil per step)")
                   .integer("substeps", 1,
                            "explicit shift steps per time step, each with dt / substeps and maxShift / substeps, the "
                            "concentration gradient recomputed at the shifted positions over the step's pairs: the "
                            "shift per unit time A stays while the diffusion number per substep, A cfl / substeps, "
                            "stays below about 0.4 at a larger cfl (one rank only)",
                            ParameterRange().atLeast(1))
                   .choice("limiter", "none", {"none", "bounded"},
                           "bound on the corrected velocity: none, or bounded, each component within the range of the "
                           "particle's own value, its fluid neighbours' and its wall neighbours' surface velocities "
                           "(Barth & Jespersen 1989; for lid corners, where grad u is singular)"));

namespace {
// diffusionLimit caps the strain speed; with the other speeds it would be ignored (their diffusion number is A cfl)
std::optional<UserError> diffusionLimitProblem(const ParameterValues& p) {
  if (p.choice("shifting.speed") == "strain" || !p.given("shifting.diffusionLimit")) return std::nullopt;
  return UserError(p.location("shifting.diffusionLimit"), "applies to speed: strain only",
                   "remove it, or set shifting.speed: strain (with the particle's speed the diffusion number is A cfl)");
}
} // namespace
SPH_PARAMETER_RULE(kSolverSection, diffusionLimitProblem);

// The quadratic correction's Hessian model: every second derivative of FULL_INVERSE2's Taylor system.
constexpr const char* kHessianModel = "FULL_INVERSE2_HESSIAN";

// grad C_i = sum_j V_j [1 + R (w_ij / W(dx))^n] grad w_ij over the pairs of nl, for the fluid rows (0 elsewhere).
template <int D>
void concentrationGradient(const NeighbourList<D>& nl, const Eigen::VectorXd& volume, const std::vector<char>& fluid, double R,
                           double n, double Wdx, Eigen::Matrix<double, D, Eigen::Dynamic>& g) {
  g = Eigen::Matrix<double, D, Eigen::Dynamic>::Zero(D, nl.size());
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < nl.size(); ++i) {
    if (!fluid[size_t(i)]) continue;
    Vec<D> gC = Vec<D>::Zero();
    for (Index q = nl.begin(i); q < nl.end(i); ++q) {
      const double ratio = nl.w[q] / Wdx;
      const double rn = n == 4.0 ? (ratio * ratio) * (ratio * ratio) : std::pow(ratio, n);
      gC += volume[nl.neighbour[size_t(q)]] * (1.0 + R * rn) * nl.gradW(q);
    }
    g.col(i) = gC;
  }
}

// W(dx), the tensile term's reference value.
template <int D> double kernelAtSpacing(const IsphSettings<D>& s, double h) {
  return withKernel(s.kernel, [&](auto tag) { return KernelEval<decltype(tag), D>(h).W(s.dx); });
}

template <int D> class ShiftingConcentration : public StepModule<D> {
public:
  ShiftingConcentration(double R, double n, std::unique_ptr<Operator<D>> hessian) : R_(R), n_(n), hessian_(std::move(hessian)) {}
  static std::unique_ptr<StepModule<D>> create(const StepScene<D>& scene) {
    const ParameterValues& p = scene.settings.parameters;
    if (!p.flag("shifting.enabled")) return nullptr;
    std::unique_ptr<Operator<D>> hessian;
    if (p.choice("shifting.correction") == "quadratic") {
      SPH_CHECK(scene.registry, "shifting: no plugin registry in the step scene");
      hessian = scene.registry->template make<D>(kHessianModel, OperatorKind::Hessian, {});
    }
    return std::make_unique<ShiftingConcentration>(p.number("shifting.R"), p.number("shifting.n"), std::move(hessian));
  }
  std::string describe() const override {
    return hessian_ ? "shifting(concentration gradient, " + std::string(kHessianModel) + ")" : "shifting(concentration gradient)";
  }
  void run(StepState<D>& st) override {
    const auto& nl = st.neighbours;
    concentrationGradient<D>(nl, st.cloud.volume, st.solver.fluid, R_, n_, kernelAtSpacing(st.settings, nl.h),
                             st.concentrationGradient);
    if (hessian_) st.shiftingHessian = hessian_->build(st.cloud, nl); // the quadratic correction's, at the same geometry
  }

private:
  double R_, n_;
  std::unique_ptr<Operator<D>> hessian_;
};

template <int D> class ShiftingMove : public StepModule<D> {
public:
  struct Settings {
    double A, maxShift;
    bool quadratic;
    double referenceSpeed; // 0: the particle's own speed
    double diffusionLimit; // > 0: the strain speed h |S|, capped so that D dt / h^2 <= diffusionLimit
    bool bounded;
    int substeps;
    double R, n; // the concentration gradient's tensile term, for the substeps after the first
  };
  explicit ShiftingMove(Settings c) : c_(c) {}
  static std::unique_ptr<StepModule<D>> create(const StepScene<D>& scene) {
    const ParameterValues& p = scene.settings.parameters;
    if (!p.flag("shifting.enabled")) return nullptr;
    const std::string speed = p.choice("shifting.speed");
    double referenceSpeed = 0; // 0: the particle's own speed
    if (speed == "reference") {
      if (!(scene.referenceVelocity > 0))
        throw UserError(p.location("shifting.speed"), "shifting.speed: reference needs a reference velocity",
                        "set referenceVelocity in system/solver.yaml, or give the scene a moving wall");
      referenceSpeed = scene.referenceVelocity;
    }
    const int substeps = int(p.integer("shifting.substeps"));
    if (substeps > 1 && scene.ranks > 1)
      throw UserError(p.location("shifting.substeps"), "shifting.substeps > 1 runs on one rank only",
                      "the substeps' gradient would see the other ranks' particles before their shift; run on one rank "
                      "(threads) or set substeps: 1");
    return std::make_unique<ShiftingMove>(Settings{p.number("shifting.A"), p.number("shifting.maxShift"),
                                                   p.choice("shifting.correction") == "quadratic", referenceSpeed,
                                                   speed == "strain" ? p.number("shifting.diffusionLimit") : 0.0,
                                                   p.choice("shifting.limiter") == "bounded", substeps,
                                                   p.number("shifting.R"), p.number("shifting.n")});
  }
  std::string describe() const override {
    const std::string speed = c_.diffusionLimit > 0 ? ", h |S|, D dt / h^2 <= " + formatNumber(c_.diffusionLimit)
                              : c_.referenceSpeed > 0 ? ", U_ref " + formatNumber(c_.referenceSpeed) : "";
    return "shifting(Fickian, A=" + formatNumber(c_.A) + speed + (c_.substeps > 1 ? ", " + std::to_string(c_.substeps) + " substeps" : "") +
           (c_.quadratic ? ", quadratic correction" : "") + (c_.bounded ? ", bounded" : "") + ")";
  }
  void run(StepState<D>& st) override {
    const auto& s = st.settings;
    auto& X = st.cloud;
    const Index n = st.n;
    const auto& fluid = st.solver.fluid;
    auto& u = X.vector("velocity");
    auto& p = X.scalar("pressure");
    auto& shift = X.vector("shift");
    shift.setZero(n, D);
    const std::vector<Eigen::VectorXd> gu = velocityGradient<D>(st.gradient, u); // d u_a / d x_c at a * D + c
    // The speed in D = A h speed dt, per particle, from the step's velocity.
    const double dt = st.dt / c_.substeps, lim = c_.maxShift * s.dx / c_.substeps; // per substep
    Eigen::VectorXd speed(n);
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
      if (!fluid[size_t(i)]) continue;
      speed[i] = u.row(i).norm();
      if (c_.diffusionLimit > 0) // h |S| = h sqrt(2 S:S), capped where D dt / h^2 = A speed dt / h reaches the limit
        speed[i] = std::min(st.h * std::sqrt(2 * strainRateSquared<D>(gu, i)), c_.diffusionLimit * st.h / (c_.A * dt));
      else if (c_.referenceSpeed > 0)
        speed[i] = c_.referenceSpeed;
    }
    // The shift, in substeps: each from the concentration gradient at the positions the earlier ones reached, over
    // the step's pairs (a pair that enters the support within the step is left out, one that leaves it has w = 0).
    const Eigen::MatrixXd start = c_.substeps > 1 ? Eigen::MatrixXd(X.position) : Eigen::MatrixXd();
    const auto& nl = st.neighbours;
    const PairPattern pairs = c_.substeps > 1 ? PairPattern{nl.offset, nl.neighbour, nl.searchedRows} : PairPattern{};
    Eigen::Matrix<double, D, Eigen::Dynamic> movedGradient;
    for (int k = 0; k < c_.substeps; ++k) {
      const Eigen::Matrix<double, D, Eigen::Dynamic>* gC = &st.concentrationGradient;
      if (k > 0) {
        X.position = start + shift;
        const NeighbourList<D> moved =
            filterNeighbourList<D>(pairs, X, s.domain, {s.kernel, nl.h, s.backend, nullptr, nl.pairCount()});
        concentrationGradient<D>(moved, X.volume, fluid, c_.R, c_.n, kernelAtSpacing(s, nl.h), movedGradient);
        gC = &movedGradient;
      }
#pragma omp parallel for schedule(static)
      for (Index i = 0; i < n; ++i) {
        if (!fluid[size_t(i)]) continue;
        Vec<D> dr = -c_.A * st.h * speed[i] * dt * gC->col(i);
        if (st.surface.nearSurface(i)) { // along the free surface only (Lind et al. 2012); spray not at all
          const Vec<D> nrm = st.surface.normal.col(i);
          dr = st.surface.layer[size_t(i)] == SurfaceLayer::Isolated ? Vec<D>::Zero() : Vec<D>(dr - dr.dot(nrm) * nrm);
        }
        const double len = dr.norm();
        if (len > lim) dr *= lim / len;
        shift.row(i) += dr.transpose();
      }
    }
    if (c_.substeps > 1) X.position = start; // moved by the whole shift below
    // Second derivatives (quadratic correction): hu[a][m] = H_m of u_a, hp[m] of p, m over dxx, dyy, (dzz,) dxy, ...
    constexpr int kH = D * (D + 1) / 2;
    std::vector<std::array<Eigen::VectorXd, kH>> hu;
    std::array<Eigen::VectorXd, kH> hp;
    if (c_.quadratic) {
      const Stencil& H = st.shiftingHessian;
      hu.resize(D);
      for (int m = 0; m < kH; ++m) {
        for (int a = 0; a < D; ++a) hu[size_t(a)][size_t(m)] = H.apply(m, u.col(a));
        hp[size_t(m)] = H.apply(m, p);
      }
    }
    // 1/2 dr . H dr from the components dxx, dyy, (dzz,) dxy, (dyz, dzx) of a Hessian at row i.
    const auto quadratic = [](const Vec<D>& dr, const std::array<Eigen::VectorXd, kH>& h, Index i) {
      double q = 0;
      for (int d = 0; d < D; ++d) q += 0.5 * dr[d] * dr[d] * h[size_t(d)][i];
      if constexpr (D == 2) q += dr[0] * dr[1] * h[2][i];
      else q += dr[0] * dr[1] * h[3][i] + dr[1] * dr[2] * h[4][i] + dr[2] * dr[0] * h[5][i];
      return q;
    };
    // limiter: bounded. The data around each particle: the velocity before the correction at fluid particles,
    // the surface velocity U(b) of each wall model's particles.
    typename ParticleCloud<D>::VectorField data;
    if (c_.bounded) {
      data = u;
      for (const auto& wp : st.solver.wallPoints)
        for (size_t k = 0; k < wp.size(); ++k) data.row(wp.particle[k]) = wp.velocity[k].transpose();
    }
    const Stencil& pattern = st.gradient;
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
      if (!fluid[size_t(i)]) continue;
      const Vec<D> dr = shift.row(i).transpose();
      Vec<D> lo = Vec<D>::Zero(), hi = Vec<D>::Zero();
      if (c_.bounded) {
        lo = hi = data.row(i).transpose();
        for (Index q = pattern.begin(i); q < pattern.end(i); ++q) {
          const Vec<D> v = data.row(pattern.neighbour(q)).transpose();
          lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
        }
      }
      for (int a = 0; a < D; ++a) {
        for (int c = 0; c < D; ++c) u(i, a) += dr[c] * gu[size_t(a * D + c)][i];
        if (c_.quadratic) u(i, a) += quadratic(dr, hu[size_t(a)], i);
        if (c_.bounded) u(i, a) = std::clamp(u(i, a), lo[a], hi[a]);
      }
      for (int c = 0; c < D; ++c) p[i] += dr[c] * st.pressureGradient[size_t(c)][i];
      if (c_.quadratic) p[i] += quadratic(dr, hp, i);
      X.position.row(i) += dr.transpose();
    }
  }

private:
  Settings c_;
};

SPH_STEP_MODULE(ShiftingConcentration, "shiftingGradient", 250,
                "the concentration gradient of particle shifting, from the pair geometry of the neighbour list");
SPH_STEP_MODULE(ShiftingMove, "shifting", 600, "Fickian particle shifting and the Taylor correction of the moved values");

} // namespace sph
