// Exactness class of every registered operator model, on disordered random clouds in 2D and 3D.
//
// Each model declares the monomials it reproduces (ModelInfo::exactFor). For every declared monomial the
// stencil must reproduce the exact derivative to <= 1e-10 relative error at interior particles; for every
// quadratic monomial NOT declared, the error must be visible (> 1e-6), so a class cannot be under-declared
// silently either. Cubic tokens ("x3", "x2y", "xyz", ...) are checked where a model declares them. New models are picked up from the registry with no edit here.
#include "sph/core/Lattice.hpp"
#include "sph/operators/Operator.hpp"
#include "sph/plugin/Registry.hpp"

#include "../support/StaticRegistry.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cctype>
#include <cmath>

using namespace sph;

namespace {

const Registry& registry() { return staticRegistry(); }

// A monomial token as exponents: "1", "x", "x2", "xy", "x3", "x2y", "xyz", ...; "r2" is |r|^2 (a sum of three).
using Exponents = std::array<int, 3>;
std::vector<Exponents> parseToken(const std::string& t) {
  if (t == "1") return {{0, 0, 0}};
  if (t == "r2") return {{2, 0, 0}, {0, 2, 0}, {0, 0, 2}};
  Exponents e{0, 0, 0};
  for (size_t k = 0; k < t.size(); ++k) {
    const int a = t[k] - 'x';
    const bool power = k + 1 < t.size() && std::isdigit(static_cast<unsigned char>(t[k + 1]));
    e[size_t(a)] += power ? t[++k] - '0' : 1;
  }
  return {e};
}
int degree(const std::string& t) {
  const auto e = parseToken(t).front();
  return e[0] + e[1] + e[2];
}
// d^(order) of x^e along the axes `along` (each entry one derivative), at x.
template <int D> double derivative(const Exponents& e, std::vector<int> along, const Vec<D>& x) {
  Exponents p = e;
  double c = 1;
  for (int a : along) {
    c *= p[size_t(a)];
    p[size_t(a)] = std::max(0, p[size_t(a)] - 1);
  }
  if (c == 0) return 0;
  for (int a = 0; a < 3; ++a)
    if (p[size_t(a)] > 0) {
      if (a >= D) return 0; // a z monomial in 2D is zero on the cloud... and never declared
      c *= std::pow(x[a], p[size_t(a)]);
    }
  return c;
}
template <int D> double monomial(const std::string& t, const Vec<D>& x) {
  double v = 0;
  for (const auto& e : parseToken(t)) v += derivative<D>(e, {}, x);
  return v;
}
template <int D> double exactDerivative(const std::string& t, OperatorKind kind, int comp, const Vec<D>& x) {
  if (kind == OperatorKind::Interpolation) return monomial<D>(t, x);
  const std::string n = componentNames(kind, D)[size_t(comp)];
  double v = 0;
  for (const auto& e : parseToken(t)) {
    if (kind == OperatorKind::Gradient) v += derivative<D>(e, {n[0] - 'x'}, x);
    else if (kind == OperatorKind::Laplacian)
      for (int d = 0; d < D; ++d) v += derivative<D>(e, {d, d}, x);
    else v += derivative<D>(e, {n[1] - 'x', n[2] - 'x'}, x); // "dxy"
  }
  return v;
}

// The quadratic tokens (checked both ways) and the cubic ones (checked where declared).
std::vector<std::string> tokensFor(int D) {
  if (D == 2) return {"1", "x", "y", "x2", "y2", "xy", "r2", "x3", "y3", "x2y", "y2x"};
  return {"1", "x", "y", "z", "x2", "y2", "z2", "xy", "yz", "zx", "r2", "x3", "y3", "z3", "x2y", "x2z", "y2x", "y2z", "z2x", "z2y", "xyz"};
}

template <int D> void checkModel(const ModelEntry& e) {
  const Index n = D == 2 ? 24 : 10;
  const double dx = 1.0 / double(n);
  auto cloud = makeCubeLattice<D>(0.0, n, dx, 0.3, 7);
  Box<D> box;
  auto nl = buildNeighbourList<D>(cloud, box, {KernelType::WendlandC2, 1.3 * dx, NeighbourBackend::CellList});
  auto op = registry().make<D>(e.info.name, e.info.kind);
  Stencil s = op->build(cloud, nl);
  const double margin = nl.radius + 0.5 * dx;
  for (const auto& t : tokensFor(D)) {
    const bool declared = std::find(e.info.exactFor.begin(), e.info.exactFor.end(), t) != e.info.exactFor.end() ||
                          (t.size() == 1 && t != "1" && std::find(e.info.exactFor.begin(), e.info.exactFor.end(), "x") !=
                                                            e.info.exactFor.end());
    Eigen::VectorXd phi(cloud.size());
    for (Index i = 0; i < cloud.size(); ++i) phi[i] = monomial<D>(t, cloud.x(i));
    for (int c = 0; c < s.componentCount(); ++c) {
      const Eigen::VectorXd out = s.apply(c, phi);
      ASSERT_TRUE(out.allFinite()) << e.info.name;
      double maxRel = 0;
      for (Index i = 0; i < cloud.size(); ++i) {
        const Vec<D> x = cloud.x(i);
        if ((x.array() < margin).any() || (x.array() > 1.0 - margin).any()) continue;
        const double ex = exactDerivative<D>(t, e.info.kind, c, x);
        maxRel = std::max(maxRel, std::abs(out[i] - ex) / std::max(1.0, std::abs(ex)));
      }
      if (declared) {
        EXPECT_LE(maxRel, 1e-10) << e.info.name << " " << D << "D should be exact for " << t << " (component "
                                 << s.components[size_t(c)] << ")";
      } else if (t.size() == 2 && degree(t) == 2 && e.info.kind != OperatorKind::Interpolation &&
                 e.info.kind != OperatorKind::Gradient) {
        // an undeclared quadratic must visibly fail on a disordered cloud (only components it affects)
        const bool affects = std::abs(exactDerivative<D>(t, e.info.kind, c, Vec<D>::Constant(0.5))) > 0 ||
                             e.info.kind == OperatorKind::Laplacian;
        if (affects && maxRel < 1e-6)
          ADD_FAILURE() << e.info.name << " " << D << "D reproduces " << t << " (error " << maxRel
                        << ") but does not declare it";
      }
    }
  }
}

} // namespace

TEST(OperatorExactness, EveryModel2D) {
  ASSERT_GE(registry().list().size(), 10u);
  for (auto* e : registry().list()) {
    SCOPED_TRACE(e->info.name);
    checkModel<2>(*e);
  }
}
TEST(OperatorExactness, EveryModel3D) {
  for (auto* e : registry().list()) {
    SCOPED_TRACE(e->info.name);
    checkModel<3>(*e);
  }
}

// The divergence built from CORRECTED_GRADIENT is exact for every linear vector field (and the uncorrected one
// is not, on a disordered cloud: the negative control).
TEST(OperatorExactness, DivergenceOfLinearFieldIsExact) {
  const Index n = 20;
  const double dx = 1.0 / double(n);
  auto cloud = makeCubeLattice<2>(0.0, n, dx, 0.3, 3);
  Box<2> box;
  auto nl = buildNeighbourList<2>(cloud, box, {KernelType::WendlandC2, 1.3 * dx, NeighbourBackend::CellList});
  Eigen::MatrixXd u(cloud.size(), 2);
  for (Index i = 0; i < cloud.size(); ++i) {
    const Vec<2> x = cloud.x(i);
    u(i, 0) = 2.0 * x[0] - x[1] + 0.5; // div u = 2 + 3 = 5
    u(i, 1) = 4.0 * x[0] + 3.0 * x[1];
  }
  const auto corrected = divergence(registry().make<2>("CORRECTED_GRADIENT", OperatorKind::Gradient)->build(cloud, nl), u);
  const auto plain = divergence(registry().make<2>("UNCORRECTED_GRADIENT", OperatorKind::Gradient)->build(cloud, nl), u);
  double worstCorrected = 0, worstPlain = 0;
  for (Index i = 0; i < cloud.size(); ++i) {
    worstCorrected = std::max(worstCorrected, std::abs(corrected[i] - 5.0));
    worstPlain = std::max(worstPlain, std::abs(plain[i] - 5.0));
  }
  EXPECT_LT(worstCorrected, 1e-10);
  EXPECT_GT(worstPlain, 1e-3);
}

// QUADRATIC_GRADIENT needs 5 neighbours in general position (2D). On a 3 x 3 lattice with a support of 1.5 dx
// the corners have 3 neighbours and the edge midpoints 5 on two lattice lines (where d^2 = d, so the fit is
// singular): every row but the centre's falls back to CORRECTED_GRADIENT, is counted, and stays exact for a
// linear field; the centre (8 neighbours) is exact for a quadratic.
TEST(OperatorExactness, QuadraticGradientFallsBackWhereTheFitIsSingular) {
  auto cloud = makeCubeLattice<2>(0.0, 3, 1.0);
  Box<2> box;
  auto nl = buildNeighbourList<2>(cloud, box, {KernelType::WendlandC2, 0.75, NeighbourBackend::CellList});
  const Stencil s = registry().make<2>("QUADRATIC_GRADIENT", OperatorKind::Gradient)->build(cloud, nl);
  Index centre = -1, fewer = 0;
  for (Index i = 0; i < cloud.size(); ++i) {
    if (nl.count(i) == 8) centre = i;
    if (nl.count(i) < 8) ++fewer;
  }
  ASSERT_GE(centre, 0);
  EXPECT_EQ(s.stats.fallbackRows, fewer);
  Eigen::VectorXd lin(cloud.size()), quad(cloud.size());
  for (Index i = 0; i < cloud.size(); ++i) {
    const Vec<2> x = cloud.x(i);
    lin[i] = 2.0 * x[0] - 3.0 * x[1] + 1.0;
    quad[i] = x[0] * x[0] + x[0] * x[1] - 2.0 * x[1] * x[1];
  }
  const Eigen::VectorXd gx = s.apply(0, lin), gy = s.apply(1, lin);
  for (Index i = 0; i < cloud.size(); ++i) {
    EXPECT_NEAR(gx[i], 2.0, 1e-12) << "row " << i;
    EXPECT_NEAR(gy[i], -3.0, 1e-12) << "row " << i;
  }
  const Vec<2> c = cloud.x(centre);
  EXPECT_NEAR(s.apply(0, quad)[centre], 2 * c[0] + c[1], 1e-12);
  EXPECT_NEAR(s.apply(1, quad)[centre], c[0] - 4 * c[1], 1e-12);
}
