// The shift of particle shifting (sph/solver/modules/Shifting.cpp) on a disordered cloud with a quadratic velocity
// and pressure and a given concentration gradient, so that the shift is known:
//  - the Taylor correction: a particle shifted by dr takes the value of the field at its new position. The
//    quadratic correction gives it exactly (to round-off); the linear one (the negative control) misses
//    1/2 dr . H dr, which the test also checks;
//  - the speed in D = A h |u| dt: with speed: reference a particle at rest is shifted by A h U_ref dt |grad C|, with
//    the particle's own speed (the negative control) it stays; a scene without a reference velocity refuses it.
#include "sph/solver/StepModule.hpp"

#include "../support/StaticRegistry.hpp"

#include <gtest/gtest.h>

#include <random>

using namespace sph;

namespace {
// u = (q0(x), q1(x)), p = q2(x): quadratics with every second derivative non-zero.
double quadratic(int which, const Vec<2>& x) {
  const double a = x[0], b = x[1];
  switch (which) {
  case 0: return 0.3 + 0.2 * a - 0.1 * b + 0.05 * a * a + 0.03 * a * b - 0.04 * b * b;
  case 1: return -0.1 + 0.1 * a + 0.3 * b - 0.02 * a * a + 0.06 * a * b + 0.01 * b * b;
  default: return 1.0 - 0.2 * a + 0.1 * b + 0.04 * a * a - 0.05 * a * b + 0.03 * b * b;
  }
}

struct Shifted {
  double worstQuadratic = 0; // largest |value - field(x + dr)| over the interior particles
  double worstLinear = 0;    // largest |1/2 dr . H dr| of the same particles (what the linear form misses)
  double largestShift = 0;
};

// A 24 x 24 jittered lattice (dx = 1, h = 1.3) in a periodic box; only particles 5 dx or more from its faces are
// checked, so that no stencil wraps around the quadratic's period break.
Shifted shiftOnce(const std::string& correction, const std::string& speed = "particle", double referenceVelocity = 0,
                  bool atRest = false) {
  const int side = 24;
  ParticleCloud<2> cloud(side * side);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j) cloud.setX(i * side + j, Vec<2>(i + 0.5 + jitter(rng), j + 0.5 + jitter(rng)));
  cloud.volume.setOnes();
  auto& u = cloud.vector("velocity");
  auto& p = cloud.scalar("pressure");
  for (Index k = 0; k < cloud.size(); ++k) {
    u(k, 0) = atRest ? 0.0 : quadratic(0, cloud.x(k));
    u(k, 1) = atRest ? 0.0 : quadratic(1, cloud.x(k));
    p[k] = quadratic(2, cloud.x(k));
  }
  const Eigen::MatrixX2d start = cloud.position;

  IsphSettings<2> s;
  s.domain.lo = Vec<2>::Zero();
  s.domain.hi = Vec<2>::Constant(double(side));
  s.domain.periodic = {true, true};
  s.parameters.set("shifting.correction", correction);
  s.parameters.set("shifting.maxShift", 0.3);
  s.parameters.set("shifting.speed", speed);
  StepScene<2> scene{s, false, {}, "ilu0", false};
  scene.registry = &staticRegistry();
  scene.referenceVelocity = referenceVelocity;
  std::unique_ptr<StepModule<2>> concentration, module;
  for (const auto& e : stepModules<2>()) {
    if (e.name == "shiftingGradient") concentration = e.make(scene);
    if (e.name == "shifting") module = e.make(scene);
  }
  EXPECT_TRUE(concentration && module);
  if (!concentration || !module) return {};

  SolverState<2> solver;
  solver.fluid.assign(size_t(cloud.size()), 1);
  Boundaries<2> boundaries = Boundaries<2>::allFluid(cloud.size());
  StepInfo info;
  StepState<2> st{s, solver, boundaries, cloud, info};
  st.n = cloud.size();
  st.h = 1.3;
  st.dt = atRest ? 0.01 : 0.5;
  st.neighbours = buildNeighbourList<2>(cloud, s.domain, {s.kernel, st.h, s.backend, nullptr, 0});
  st.gradient = staticRegistry().make<2>("QUADRATIC_GRADIENT", OperatorKind::Gradient, {})->build(cloud, st.neighbours);
  for (int c = 0; c < 2; ++c) st.pressureGradient[size_t(c)] = st.gradient.apply(c, p);
  concentration->run(st); // builds the quadratic correction's Hessian while the list holds the pair geometry
  st.concentrationGradient.resize(2, cloud.size());
  for (Index k = 0; k < cloud.size(); ++k) // replaced by a known one: dr = -A h |u| dt grad C
    st.concentrationGradient.col(k) = Vec<2>(0.3 * std::sin(0.4 * k), 0.3 * std::cos(0.7 * k));
  st.neighbours.releasePairGeometry(); // as the PPE phase does before the shift
  module->run(st);

  Shifted out;
  for (Index k = 0; k < cloud.size(); ++k) {
    const Vec<2> x0 = start.row(k).transpose(), x = cloud.x(k), dr = x - x0;
    if ((x0.array() < 5.0).any() || (x0.array() > side - 5.0).any()) continue;
    out.largestShift = std::max(out.largestShift, dr.norm());
    const double values[3] = {u(k, 0), u(k, 1), p[k]};
    for (int f = 0; f < 3; ++f) {
      out.worstQuadratic = std::max(out.worstQuadratic, std::abs(values[f] - quadratic(f, x)));
      // 1/2 dr . H dr of the quadratic, from its exact value: q(x0 + dr) - q(x0) - dr . grad q(x0)
      const double e = 1e-6;
      const Vec<2> g((quadratic(f, x0 + Vec<2>(e, 0)) - quadratic(f, x0 - Vec<2>(e, 0))) / (2 * e),
                     (quadratic(f, x0 + Vec<2>(0, e)) - quadratic(f, x0 - Vec<2>(0, e))) / (2 * e));
      out.worstLinear = std::max(out.worstLinear, std::abs(quadratic(f, x) - quadratic(f, x0) - dr.dot(g)));
    }
  }
  return out;
}
} // namespace

TEST(ShiftingMove, QuadraticCorrectionGivesAQuadraticFieldAtTheShiftedPosition) {
  const Shifted q = shiftOnce("quadratic");
  EXPECT_GT(q.largestShift, 0.1); // the particles did move, by up to maxShift dx
  EXPECT_LT(q.worstQuadratic, 1e-10);
}

TEST(ShiftingMove, LinearCorrectionMissesTheSecondOrderTerm) {
  const Shifted l = shiftOnce("linear");
  EXPECT_GT(l.worstLinear, 1e-3);
  EXPECT_GT(l.worstQuadratic, 0.5 * l.worstLinear); // its error is that term
  EXPECT_LT(l.worstQuadratic, 1.0001 * l.worstLinear + 1e-10);
}

TEST(ShiftingMove, ReferenceSpeedShiftsParticlesAtRest) {
  // |dr| = A h U_ref dt |grad C| = 2 * 1.3 * 10 * 0.01 * 0.3 = 0.078 at most (|grad C| <= 0.3 sqrt(2))
  const Shifted reference = shiftOnce("linear", "reference", 10.0, true);
  EXPECT_GT(reference.largestShift, 0.05);
  EXPECT_LT(reference.largestShift, 2 * 1.3 * 10 * 0.01 * 0.3 * std::sqrt(2.0) + 1e-12);
  const Shifted own = shiftOnce("linear", "particle", 10.0, true); // at rest, D = 0
  EXPECT_EQ(own.largestShift, 0.0);
  EXPECT_THROW(shiftOnce("linear", "reference", 0.0, true), UserError); // no reference velocity
}
