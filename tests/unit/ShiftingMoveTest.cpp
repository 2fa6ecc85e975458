// The shift of particle shifting (sph/solver/modules/Shifting.cpp) on a disordered cloud with a quadratic velocity
// and pressure and a given concentration gradient, so that the shift is known:
//  - the Taylor correction: a particle shifted by dr takes the value of the field at its new position. The
//    quadratic correction gives it exactly (to round-off, in 2D and 3D); the linear one (the negative control) misses
//    1/2 dr . H dr, which the test also checks;
//  - the speed in D = A h |u| dt: with speed: reference a particle at rest is shifted by A h U_ref dt |grad C|, with
//    the particle's own speed (the negative control) it stays; a scene without a reference velocity refuses it;
//    with speed: strain the shift per unit concentration gradient is A h (h |S|) dt in a simple shear (|S| = its
//    rate), capped at diffusionLimit h^2 in a fast one, and nothing in a rigid rotation (S = 0), which the
//    particle's own speed (the negative control) does shift; diffusionLimit with another speed is refused;
//  - substeps: an explicit shift at diffusion number 1.2 overshoots and disorders the particles (the negative
//    control), the same shift in four substeps orders them; substeps on several ranks are refused;
//  - limiter: bounded leaves the smooth fields' corrected values as they are, bit for bit, and keeps a velocity
//    with a jump (a unit step across x = 12, where grad u is O(1/dx)) within [0, 1], which the unbounded
//    correction (the negative control) overshoots.
#include "sph/solver/StepModule.hpp"

#include "../support/StaticRegistry.hpp"

#include <gtest/gtest.h>

#include <random>

using namespace sph;

namespace {
// Velocity component `which` < D, or the pressure (which = D): quadratics with every second derivative non-zero
// (in 3D also the z terms).
template <int D> double quadratic(int which, const Vec<D>& x) {
  const double a = x[0], b = x[1], c = D == 3 ? x[D - 1] : 0.0;
  const double z = D == 3 ? 0.02 * c * c - 0.03 * a * c + 0.04 * b * c + 0.1 * c : 0.0;
  switch (which == D ? 2 : which) {
  case 0: return 0.3 + 0.2 * a - 0.1 * b + 0.05 * a * a + 0.03 * a * b - 0.04 * b * b + z;
  case 1: return -0.1 + 0.1 * a + 0.3 * b - 0.02 * a * a + 0.06 * a * b + 0.01 * b * b - z;
  default: return 1.0 - 0.2 * a + 0.1 * b + 0.04 * a * a - 0.05 * a * b + 0.03 * b * b + 2 * z;
  }
}

// The velocity field: the quadratics above, at rest, a simple shear u = (rate (y - 12), 0), a rigid rotation
// u = rate (-(y - 12), x - 12) or a uniform flow u = (rate, 0).
enum class Flow { Quadratic, AtRest, Shear, Rotation, Uniform };

struct Setup {
  std::string correction = "linear", speed = "particle";
  double referenceVelocity = 0;
  Flow flow = Flow::Quadratic;
  std::string limiter = "none";
  bool jump = false; // u_x a unit step across x = 12 instead
  double rate = 0;   // of the shear, the rotation or the uniform flow
  double diffusionLimit = 0; // 0: the default
  // The shift's own concentration gradient at the jittered positions, instead of a given one (the substeps'
  // gradients always are their own), and the time step (0: 0.01 at rest, else 0.5).
  bool ownGradient = false;
  double dt = 0;
  int substeps = 1;
  double maxShift = 0.3; // dx per step
};

struct Shifted {
  double lowestU = 0, highestU = 0; // range of the corrected u_x over the interior particles
  double worstQuadratic = 0; // largest |value - field(x + dr)| over the interior particles
  double worstLinear = 0;    // largest |1/2 dr . H dr| of the same particles (what the linear form misses)
  double largestShift = 0;
  double leastPerGradient = 0, mostPerGradient = 0; // range of |dr| / |grad C| over the interior particles
  double gradientBefore = 0, gradientAfter = 0;      // RMS |grad C| over the interior, before and after the shift
};

// A jittered lattice (24 x 24, or 12^3; dx = 1, h = 1.3) in a periodic box; only particles 3 dx or more from its
// faces (beyond the support 2.6 dx) are checked, so that no stencil wraps around the quadratic's period break.
template <int D> Shifted shiftOnce(const Setup& o) {
  const int side = D == 2 ? 24 : 12;
  const Index n = D == 2 ? side * side : side * side * side;
  ParticleCloud<D> cloud(n);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  for (Index k = 0; k < n; ++k) {
    Vec<D> x;
    for (int d = 0, rest = int(k); d < D; ++d, rest /= side) x[d] = rest % side + 0.5 + jitter(rng);
    cloud.setX(k, x);
  }
  cloud.volume.setOnes();
  auto& u = cloud.vector("velocity");
  auto& p = cloud.scalar("pressure");
  for (Index k = 0; k < n; ++k) {
    const Vec<D> x = cloud.x(k);
    for (int a = 0; a < D; ++a) u(k, a) = o.flow == Flow::Quadratic ? quadratic<D>(a, x) : 0.0;
    if (o.flow == Flow::Shear) u(k, 0) = o.rate * (x[1] - 12);
    if (o.flow == Flow::Rotation) u(k, 0) = -o.rate * (x[1] - 12), u(k, 1) = o.rate * (x[0] - 12);
    if (o.flow == Flow::Uniform) u(k, 0) = o.rate;
    if (o.jump) u(k, 0) = cloud.x(k)[0] < 12 ? 0.0 : 1.0;
    p[k] = quadratic<D>(D, cloud.x(k));
  }
  const auto start = cloud.position;

  IsphSettings<D> s;
  s.domain.lo = Vec<D>::Zero();
  s.domain.hi = Vec<D>::Constant(double(side));
  for (int d = 0; d < D; ++d) s.domain.periodic[size_t(d)] = true;
  s.parameters.set("shifting.correction", o.correction);
  s.parameters.set("shifting.maxShift", o.maxShift);
  s.parameters.set("shifting.speed", o.speed);
  s.parameters.set("shifting.limiter", o.limiter);
  s.parameters.set("shifting.substeps", static_cast<long long>(o.substeps));
  if (o.diffusionLimit > 0) s.parameters.set("shifting.diffusionLimit", o.diffusionLimit);
  StepScene<D> scene{s, false, {}, "ilu0", false};
  scene.registry = &staticRegistry();
  scene.referenceVelocity = o.referenceVelocity;
  std::unique_ptr<StepModule<D>> concentration, module;
  for (const auto& e : stepModules<D>()) {
    if (e.name == "shiftingGradient") concentration = e.make(scene);
    if (e.name == "shifting") module = e.make(scene);
  }
  EXPECT_TRUE(concentration && module);
  if (!concentration || !module) return {};

  SolverState<D> solver;
  solver.fluid.assign(size_t(cloud.size()), 1);
  Boundaries<D> boundaries = Boundaries<D>::allFluid(cloud.size());
  StepInfo info;
  StepState<D> st{s, solver, boundaries, cloud, info};
  st.n = cloud.size();
  st.h = 1.3;
  st.dt = o.dt > 0 ? o.dt : o.flow == Flow::AtRest ? 0.01 : 0.5;
  st.neighbours = buildNeighbourList<D>(cloud, s.domain, {s.kernel, st.h, s.backend, nullptr, 0});
  st.gradient = staticRegistry().make<D>("QUADRATIC_GRADIENT", OperatorKind::Gradient, {})->build(cloud, st.neighbours);
  for (int c = 0; c < D; ++c) st.pressureGradient[size_t(c)] = st.gradient.apply(c, p);
  concentration->run(st); // builds the quadratic correction's Hessian while the list holds the pair geometry
  const auto interior = [&](Index k) {
    const Vec<D> x0 = start.row(k).transpose();
    return !(x0.array() < 3.0).any() && !(x0.array() > side - 3.0).any();
  };
  const auto rmsGradient = [&] {
    double sum = 0, count = 0;
    for (Index k = 0; k < cloud.size(); ++k)
      if (interior(k)) sum += st.concentrationGradient.col(k).squaredNorm(), ++count;
    return std::sqrt(sum / count);
  };
  Shifted out;
  if (o.ownGradient) out.gradientBefore = rmsGradient();
  else {
    st.concentrationGradient.resize(D, cloud.size());
    for (Index k = 0; k < cloud.size(); ++k) // replaced by a known one: dr = -A h |u| dt grad C
      for (int d = 0; d < D; ++d) st.concentrationGradient(d, k) = 0.3 * (d == 1 ? std::cos(0.7 * k) : std::sin((0.4 + 0.3 * d) * k));
  }
  const Eigen::Matrix<double, D, Eigen::Dynamic> givenGradient = st.concentrationGradient;
  st.neighbours.releasePairGeometry(); // as the PPE phase does before the shift
  module->run(st);
  if (o.ownGradient) { // grad C at the shifted positions
    st.neighbours = buildNeighbourList<D>(cloud, s.domain, {s.kernel, st.h, s.backend, nullptr, 0});
    concentration->run(st);
    out.gradientAfter = rmsGradient();
  }

  out.lowestU = out.leastPerGradient = 1e300, out.highestU = -1e300;
  for (Index k = 0; k < cloud.size(); ++k) {
    if (!interior(k)) continue;
    const Vec<D> x0 = start.row(k).transpose(), x = cloud.x(k), dr = x - x0;
    out.largestShift = std::max(out.largestShift, dr.norm());
    const double perGradient = dr.norm() / givenGradient.col(k).norm();
    out.leastPerGradient = std::min(out.leastPerGradient, perGradient);
    out.mostPerGradient = std::max(out.mostPerGradient, perGradient);
    out.lowestU = std::min(out.lowestU, u(k, 0)), out.highestU = std::max(out.highestU, u(k, 0));
    for (int f = 0; f <= D; ++f) { // the velocity components, then the pressure
      const double value = f < D ? u(k, f) : p[k];
      out.worstQuadratic = std::max(out.worstQuadratic, std::abs(value - quadratic<D>(f, x)));
      // 1/2 dr . H dr of the quadratic, from its exact value: q(x0 + dr) - q(x0) - dr . grad q(x0)
      const double e = 1e-6;
      Vec<D> g;
      for (int d = 0; d < D; ++d) {
        const Vec<D> step = e * Vec<D>::Unit(d);
        g[d] = (quadratic<D>(f, x0 + step) - quadratic<D>(f, x0 - step)) / (2 * e);
      }
      out.worstLinear = std::max(out.worstLinear, std::abs(quadratic<D>(f, x) - quadratic<D>(f, x0) - dr.dot(g)));
    }
  }
  return out;
}
} // namespace

TEST(ShiftingMove, QuadraticCorrectionGivesAQuadraticFieldAtTheShiftedPosition) {
  const Shifted q2 = shiftOnce<2>({.correction = "quadratic"}), q3 = shiftOnce<3>({.correction = "quadratic"});
  EXPECT_GT(q2.largestShift, 0.1); // the particles did move, by up to maxShift dx
  EXPECT_GT(q3.largestShift, 0.1);
  EXPECT_LT(q2.worstQuadratic, 1e-10);
  EXPECT_LT(q3.worstQuadratic, 1e-10);
}

TEST(ShiftingMove, LinearCorrectionMissesTheSecondOrderTerm) {
  for (const Shifted& l : {shiftOnce<2>({}), shiftOnce<3>({})}) {
    EXPECT_GT(l.worstLinear, 1e-3);
    EXPECT_GT(l.worstQuadratic, 0.5 * l.worstLinear); // its error is that term
    EXPECT_LT(l.worstQuadratic, 1.0001 * l.worstLinear + 1e-10);
  }
}

TEST(ShiftingMove, ReferenceSpeedShiftsParticlesAtRest) {
  // |dr| = A h U_ref dt |grad C| = 2 * 1.3 * 10 * 0.01 * 0.3 = 0.078 at most (|grad C| <= 0.3 sqrt(2))
  const Shifted reference = shiftOnce<2>({.speed = "reference", .referenceVelocity = 10.0, .flow = Flow::AtRest});
  EXPECT_GT(reference.largestShift, 0.05);
  EXPECT_LT(reference.largestShift, 2 * 1.3 * 10 * 0.01 * 0.3 * std::sqrt(2.0) + 1e-12);
  const Shifted own = shiftOnce<2>({.referenceVelocity = 10.0, .flow = Flow::AtRest}); // at rest, D = 0
  EXPECT_EQ(own.largestShift, 0.0);
  EXPECT_THROW(shiftOnce<2>({.speed = "reference", .flow = Flow::AtRest}), UserError); // no reference velocity
}

TEST(ShiftingMove, StrainSpeedFollowsTheStrainRateUpToTheDiffusionLimit) {
  const double A = 2, h = 1.3, dt = 0.5; // shiftOnce's; the gradient is exact for the linear flows
  // slow shear, rate 0.1: D dt / h^2 = A rate dt = 0.1 < 0.4, so |dr| / |grad C| = A h (h rate) dt everywhere
  const Shifted slow = shiftOnce<2>({.speed = "strain", .flow = Flow::Shear, .rate = 0.1});
  EXPECT_NEAR(slow.leastPerGradient, A * h * h * 0.1 * dt, 1e-12);
  EXPECT_NEAR(slow.mostPerGradient, A * h * h * 0.1 * dt, 1e-12);
  // fast shear, rate 1.5: A rate dt = 1.5, capped at the diffusion limit, |dr| / |grad C| = limit h^2
  for (const double limit : {0.4, 0.25}) {
    const Shifted fast = shiftOnce<2>({.speed = "strain", .flow = Flow::Shear, .rate = 1.5, .diffusionLimit = limit});
    EXPECT_NEAR(fast.leastPerGradient, limit * h * h, 1e-12);
    EXPECT_NEAR(fast.mostPerGradient, limit * h * h, 1e-12);
  }
  // a rigid rotation does not strain: no shift, while the particle's own speed shifts it
  EXPECT_LT(shiftOnce<2>({.speed = "strain", .flow = Flow::Rotation, .rate = 0.1}).largestShift, 1e-12);
  EXPECT_GT(shiftOnce<2>({.flow = Flow::Rotation, .rate = 0.1}).largestShift, 0.01);
}

TEST(ShiftingMove, SubstepsKeepAnExplicitShiftBeyondItsLimitFromOvershooting) {
  // Uniform flow at speed 1: D dt / h^2 = A dt / h. The jittered lattice's own concentration gradient, RMS |grad C|
  // before and after one step of the shift, without maxShift.
  const double A = 2, h = 1.3;
  const auto shifted = [&](double diffusionNumber, int substeps) {
    return shiftOnce<2>({.flow = Flow::Uniform, .rate = 1, .ownGradient = true, .dt = diffusionNumber * h / A,
                         .substeps = substeps, .maxShift = 100});
  };
  const Shifted gentle = shifted(0.2, 1), gentle2 = shifted(0.2, 2);
  EXPECT_GT(gentle.largestShift, 0.05);
  EXPECT_LT(gentle.gradientAfter, 0.6 * gentle.gradientBefore); // within its limit one step orders the particles
  EXPECT_LT(gentle2.gradientAfter, 0.6 * gentle2.gradientBefore);
  // at diffusion number 1.2 one step overshoots: the particles end more disordered than they started (RMS
  // 0.31 -> 1.19; in four substeps 0.31 -> 0.021, and at 0.2 one step gives 0.090)
  const Shifted beyond = shifted(1.2, 1), beyond4 = shifted(1.2, 4);
  EXPECT_GT(beyond.gradientAfter, beyond.gradientBefore);
  // in four substeps of 0.3, each from the gradient where the last one left the particles, they are ordered
  EXPECT_LT(beyond4.gradientAfter, 0.3 * beyond4.gradientBefore);
}

TEST(ShiftingMove, SubstepsOnSeveralRanksAreRefused) {
  IsphSettings<2> s;
  s.parameters.set("shifting.substeps", 2LL);
  StepScene<2> scene{s, false, {}, "ilu0", false};
  const auto make = [&] {
    for (const auto& e : stepModules<2>())
      if (e.name == "shifting") return e.make(scene);
    return std::unique_ptr<StepModule<2>>();
  };
  EXPECT_TRUE(make()); // the control: one rank
  scene.ranks = 2;
  EXPECT_THROW(make(), UserError);
}

TEST(ShiftingMove, DiffusionLimitWithAnotherSpeedIsRefused) {
  ParameterValues p = ParameterValues::defaults(kSolverSection);
  p.set("shifting.diffusionLimit", 0.3);
  p.setLocation("shifting.diffusionLimit", {"system/solver.yaml", 7, 3, "shifting.diffusionLimit"});
  const std::vector<UserError> refused = checkParameterRules(p);
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_NE(std::string(refused[0].what()).find("applies to speed: strain"), std::string::npos);
  EXPECT_EQ(refused[0].where().line, 7);
  p.set("shifting.speed", std::string("strain")); // the control: accepted with the strain speed
  EXPECT_TRUE(checkParameterRules(p).empty());
}

TEST(ShiftingMove, BoundedLimiterLeavesSmoothFieldsAndBoundsAJump) {
  const Shifted free2 = shiftOnce<2>({}), bounded2 = shiftOnce<2>({.limiter = "bounded"});
  EXPECT_EQ(free2.worstQuadratic, bounded2.worstQuadratic); // the bound does not act where u is smooth
  EXPECT_EQ(free2.highestU, bounded2.highestU);
  const Shifted free3 = shiftOnce<3>({.correction = "quadratic"}), bounded3 = shiftOnce<3>({.correction = "quadratic", .limiter = "bounded"});
  EXPECT_EQ(free3.worstQuadratic, bounded3.worstQuadratic);
  // a unit step in u_x: the unbounded correction overshoots on both sides, the bounded one stays in [0, 1]
  const Shifted jump = shiftOnce<2>({.jump = true});
  EXPECT_GT(jump.highestU, 1.05);
  EXPECT_LT(jump.lowestU, -0.05);
  const Shifted limited = shiftOnce<2>({.limiter = "bounded", .jump = true});
  EXPECT_LE(limited.highestU, 1.0);
  EXPECT_GE(limited.lowestU, 0.0);
  EXPECT_GT(limited.largestShift, 0.1); // the particles did move
}
