// Operators at the edge of a cloud: the cubic fit and the per-row composite (plugins/laplacian/cubic), the widened
// neighbourhood their edge rows span (sph/neighbours/SecondRing.hpp), the support-shape indicators, the distance
// to a cloud's edge (sph/verify/CloudEdge.hpp) and the expression field of sphVerify --field.
#include "sph/core/Lattice.hpp"
#include "sph/neighbours/SecondRing.hpp"
#include "sph/operators/SupportShape.hpp"
#include "sph/verify/CloudEdge.hpp"
#include "sph/verify/StudyField.hpp"

#include "../support/StaticRegistry.hpp"

#include <gtest/gtest.h>

#include <set>

using namespace sph;

namespace {

template <int D> NeighbourList<D> listOf(const ParticleCloud<D>& cloud, double dx) {
  Box<D> box;
  return buildNeighbourList<D>(cloud, box, {KernelType::WendlandC2, 1.3 * dx, NeighbourBackend::CellList});
}

// A full cubic and its Laplacian: 2D x^3 + x^2 y - 2 x y^2 + y^3 (lap 8 y + 2 x), 3D plus z^3 + x y z - x z^2.
template <int D> double cubic(const Vec<D>& p) {
  const double x = p[0], y = p[1];
  double v = x * x * x + x * x * y - 2 * x * y * y + y * y * y;
  if constexpr (D == 3) v += p[2] * p[2] * p[2] + x * y * p[2] - x * p[2] * p[2];
  return v;
}
template <int D> double cubicLaplacian(const Vec<D>& p) {
  const double x = p[0], y = p[1];
  double l = 6 * x + 2 * y - 4 * x + 6 * y;
  if constexpr (D == 3) l += 6 * p[2] - 2 * x;
  return l;
}

// Largest Laplacian error of the cubic over every particle (edges and corners included), and over the rows a
// given way built (-1: any).
template <int D> double worstCubicError(const Stencil& s, const ParticleCloud<D>& cloud, int rowModel = -1) {
  Eigen::VectorXd phi(cloud.size());
  for (Index i = 0; i < cloud.size(); ++i) phi[i] = cubic<D>(cloud.x(i));
  const Eigen::VectorXd lap = s.apply(0, phi);
  double worst = 0;
  for (Index i = 0; i < cloud.size(); ++i)
    if (rowModel < 0 || s.rowModel.at(size_t(i)) == rowModel)
      worst = std::max(worst, std::abs(lap[i] - cubicLaplacian<D>(cloud.x(i))));
  return worst;
}

} // namespace

// On a regular lattice EDGE_CUBIC is exact for every cubic at every particle: FULL_INVERSE2 inside (its cubic error
// cancels on a symmetric support), the cubic fit on the rows near the edge and a widened cubic fit on the edge rows.
// FULL_INVERSE2 alone is not at the edge (the negative control).
TEST(EdgeCubic, ExactForCubicsAtEveryParticleOfALattice2D) {
  const Index n = 20;
  const double dx = 1.0 / double(n);
  const auto cloud = makeCubeLattice<2>(0.0, n, dx);
  const auto nl = listOf<2>(cloud, dx);
  const auto& reg = staticRegistry();
  const Stencil edge = reg.make<2>("EDGE_CUBIC", OperatorKind::Laplacian)->build(cloud, nl);
  const Stencil cubicFit = reg.make<2>("CUBIC_LAPLACIAN", OperatorKind::Laplacian)->build(cloud, nl);
  const Stencil seed = reg.make<2>("FULL_INVERSE2", OperatorKind::Laplacian)->build(cloud, nl);
  EXPECT_LT(worstCubicError<2>(edge, cloud), 1e-8);
  EXPECT_LT(worstCubicError<2>(cubicFit, cloud), 1e-8);
  EXPECT_GT(worstCubicError<2>(seed, cloud), 1e-2);
  EXPECT_EQ(edge.stats.fallbackRows, 0);
  // which way built which row: the outermost layer widened, the interior the seed's stencil
  ASSERT_EQ(edge.rowModelNames, (std::vector<std::string>{"FULL_INVERSE2", "CUBIC", "CUBIC_WIDE"}));
  ASSERT_EQ(edge.rowModel.size(), size_t(cloud.size()));
  Index wide = 0, seedRows = 0;
  for (Index i = 0; i < cloud.size(); ++i) {
    const Vec<2> x = cloud.x(i);
    const bool outer = std::min(x.minCoeff(), 1.0 - x.maxCoeff()) < dx;
    const bool inner = std::min(x.minCoeff(), 1.0 - x.maxCoeff()) > 3 * dx;
    if (outer) EXPECT_EQ(edge.rowModel[size_t(i)], 2) << "edge row " << i;
    if (inner) EXPECT_EQ(edge.rowModel[size_t(i)], 0) << "interior row " << i;
    wide += edge.rowModel[size_t(i)] == 2;
    seedRows += edge.rowModel[size_t(i)] == 0;
  }
  EXPECT_EQ(wide, 4 * (n - 1));
  EXPECT_GE(seedRows, (n - 4) * (n - 4));
  EXPECT_TRUE(seed.rowModelNames.empty() && seed.rowModel.empty());
}

// Under disorder every cubic-fitted row is exact for cubics, the widened edge rows included, in 2D and 3D.
template <int D> void cubicRowsExactUnderDisorder(Index n) {
  const double dx = 1.0 / double(n);
  const auto cloud = makeCubeLattice<D>(0.0, n, dx, 0.2, 5);
  const auto nl = listOf<D>(cloud, dx);
  const Stencil s = staticRegistry().make<D>("EDGE_CUBIC", OperatorKind::Laplacian)->build(cloud, nl);
  Index counts[3] = {0, 0, 0};
  for (auto m : s.rowModel) ++counts[m];
  EXPECT_GT(counts[1], 0);
  EXPECT_GT(counts[2], 0);
  EXPECT_LT(worstCubicError<D>(s, cloud, 1), 1e-7);
  EXPECT_LT(worstCubicError<D>(s, cloud, 2), 1e-7);
  EXPECT_EQ(s.stats.fallbackRows, 0);
}
TEST(EdgeCubic, CubicRowsExactUnderDisorder2D) { cubicRowsExactUnderDisorder<2>(20); }
TEST(EdgeCubic, CubicRowsExactUnderDisorder3D) { cubicRowsExactUnderDisorder<3>(9); }

// A widened stencil owns its pattern: rows sorted by neighbour, apply() equal to its matrix, and a copy that
// outlives the original stays valid.
TEST(EdgeCubic, WidenedStencilOwnsASortedPattern) {
  const Index n = 12;
  const double dx = 1.0 / double(n);
  const auto cloud = makeCubeLattice<2>(0.0, n, dx, 0.2, 2);
  const auto nl = listOf<2>(cloud, dx);
  Stencil copy;
  {
    const Stencil s = staticRegistry().make<2>("EDGE_CUBIC", OperatorKind::Laplacian)->build(cloud, nl);
    EXPECT_GT(s.pairs(), nl.pairCount()); // the edge rows hold more pairs than the list's
    copy = s;
  }
  Eigen::VectorXd phi(cloud.size());
  for (Index i = 0; i < cloud.size(); ++i) phi[i] = cubic<2>(cloud.x(i));
  for (Index i = 0; i < copy.rows(); ++i)
    for (Index p = copy.begin(i) + 1; p < copy.end(i); ++p) ASSERT_LT(copy.neighbour(p - 1), copy.neighbour(p));
  const Eigen::VectorXd viaMatrix = copy.toMatrix(0) * phi;
  EXPECT_LT((copy.apply(0, phi) - viaMatrix).cwiseAbs().maxCoeff(), 1e-9);
}

// secondRing finds every particle within the radius of a lattice (up to twice the support), sorted by index,
// with r_ik = x_k - x_i.
TEST(SecondRing, EqualsTheBruteForceNeighbourhoodOnALattice) {
  const Index n = 10;
  const double dx = 0.1;
  const auto cloud = makeCubeLattice<2>(0.0, n, dx, 0.1, 4);
  const auto nl = listOf<2>(cloud, dx);
  const double radius = 1.7 * nl.radius;
  std::vector<int> seen(size_t(cloud.size()), -1);
  std::vector<PairCandidate<2>> ring;
  for (Index i = 0; i < cloud.size(); ++i) {
    secondRing<2>(i, nl, radius, seen, ring);
    std::vector<int> expected;
    for (Index k = 0; k < cloud.size(); ++k)
      if (k != i && (cloud.x(k) - cloud.x(i)).norm() < radius) expected.push_back(int(k));
    ASSERT_EQ(ring.size(), expected.size()) << "row " << i;
    for (size_t m = 0; m < ring.size(); ++m) {
      ASSERT_EQ(ring[m].j, expected[m]);
      EXPECT_LT((ring[m].rij - (cloud.x(ring[m].j) - cloud.x(i))).norm(), 1e-14);
    }
  }
}

// The support-shape indicators on a lattice: fullness ~0.5 on the edge row and ~1 inside, asymmetry 0 inside.
TEST(SupportShape, FullnessAndAsymmetryOnALattice) {
  const Index n = 20;
  const double dx = 0.05;
  const auto cloud = makeCubeLattice<2>(0.0, n, dx);
  const auto nl = listOf<2>(cloud, dx);
  for (Index i = 0; i < cloud.size(); ++i) {
    const Vec<2> x = cloud.x(i);
    const double edge = std::min(x.minCoeff(), 1.0 - x.maxCoeff());
    const double f = supportFullness<2>(i, cloud, nl), a = supportAsymmetry<2>(i, cloud, nl);
    if (edge < dx) EXPECT_LT(f, kEdgeFullness) << i;
    else EXPECT_GT(f, 0.85) << i;
    if (edge > 3 * dx) {
      EXPECT_NEAR(f, 1.0, 0.05) << i;
      EXPECT_LT(a, 1e-12) << i;
    }
    if (edge < dx) EXPECT_GT(a, 0.3) << i;
  }
}

// The distance to the cloud's edge: 0 on the outer layer, k dx on the k-th layer inside.
TEST(CloudEdge, LayerDistancesOfALattice) {
  const Index n = 16;
  const double dx = 0.1;
  const auto cloud = makeCubeLattice<2>(0.0, n, dx);
  const auto nl = listOf<2>(cloud, dx);
  const auto d = edgeDistances<2>(cloud, nl);
  for (Index i = 0; i < cloud.size(); ++i) {
    const Vec<2> x = cloud.x(i);
    const double layer = std::round((std::min(x.minCoeff(), double(n) * dx - x.maxCoeff()) - 0.5 * dx) / dx);
    EXPECT_NEAR(d[size_t(i)], layer * dx, 1e-12) << i;
  }
}

// An expression field's derivatives by sixth-order differences agree with the closed form; a bad expression is a
// user error naming it.
TEST(StudyField, ExpressionDerivativesMatchClosedForm) {
  const auto f = expressionField("exp(x)*sin(2*y) + x^3*y*z", 4e-3);
  Eigen::VectorXd p(3);
  p << 0.3, -0.7, 1.1;
  const double x = p[0], y = p[1], z = p[2];
  EXPECT_NEAR(f->value(p), std::exp(x) * std::sin(2 * y) + x * x * x * y * z, 1e-14);
  EXPECT_NEAR(f->exact("x", p), std::exp(x) * std::sin(2 * y) + 3 * x * x * y * z, 1e-9);
  EXPECT_NEAR(f->exact("dxx", p), std::exp(x) * std::sin(2 * y) + 6 * x * y * z, 1e-8);
  EXPECT_NEAR(f->exact("dyy", p), -4 * std::exp(x) * std::sin(2 * y), 1e-8);
  EXPECT_NEAR(f->exact("dxy", p), 2 * std::exp(x) * std::cos(2 * y) + 3 * x * x * z, 1e-8);
  EXPECT_NEAR(f->exact("dzx", p), 3 * x * x * y, 1e-8);
  EXPECT_NEAR(f->exact("laplacian", p), -3 * std::exp(x) * std::sin(2 * y) + 6 * x * y * z, 1e-8);
  try {
    expressionField("sin(x", 1e-3);
    FAIL() << "no error for a bad expression";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("sin(x"), std::string::npos) << e.what();
  }
}
