// One local solve for two targets (Operator::buildWith, sph/operators/FullInverse2Targets.hpp): FULL_INVERSE2 built
// with FULL_INVERSE2_GRADIENT gives the stencils the two separate builds give, on a disordered cloud with an edge, in
// 2D and 3D; models that do not share the system (another gradient, other parameters) are built apart (nullopt).
#include "sph/core/Lattice.hpp"
#include "sph/operators/Operator.hpp"

#include "../support/StaticRegistry.hpp"

#include <gtest/gtest.h>

using namespace sph;

namespace {

template <int D> void checkJointBuild() {
  const Index n = D == 2 ? 30 : 9;
  const double dx = 1.0 / double(n);
  const ParticleCloud<D> cloud = makeCubeLattice<D>(0.0, n, dx, 0.3, 11);
  Box<D> box;
  box.lo.setConstant(-1);
  box.hi.setConstant(2);
  const NeighbourList<D> nl = buildNeighbourList<D>(cloud, box, {KernelType::WendlandC2, 1.2 * dx, NeighbourBackend::CellList});
  const Registry& reg = staticRegistry();
  const auto lap = reg.make<D>("FULL_INVERSE2", OperatorKind::Laplacian);
  const auto grad = reg.make<D>("FULL_INVERSE2_GRADIENT", OperatorKind::Gradient);
  const auto both = lap->buildWith(*grad, cloud, nl);
  ASSERT_TRUE(both.has_value());
  const Stencil L = lap->build(cloud, nl), G = grad->build(cloud, nl);
  ASSERT_EQ(both->first.componentCount(), 1);
  ASSERT_EQ(both->second.componentCount(), D);
  EXPECT_EQ(both->second.components, componentNames(OperatorKind::Gradient, D));
  ASSERT_EQ(both->first.pairs(), L.pairs());
  double dl = 0, dg = 0, scaleL = 0, scaleG = 0;
  for (size_t k = 0; k < L.a.size(); ++k) {
    dl = std::max(dl, std::abs(both->first.a[k] - L.a[k]));
    scaleL = std::max(scaleL, std::abs(L.a[k]));
  }
  for (size_t k = 0; k < G.a.size(); ++k) {
    dg = std::max(dg, std::abs(both->second.a[k] - G.a[k]));
    scaleG = std::max(scaleG, std::abs(G.a[k]));
  }
  EXPECT_LE(dl, 1e-14 * scaleL) << "Laplacian weights";
  EXPECT_EQ(dg, 0.0) << "gradient weights";
  EXPECT_EQ(both->first.stats.illConditioned, L.stats.illConditioned);
  // the gradient is exact for a quadratic at every interior particle
  Eigen::VectorXd phi(cloud.size());
  for (Index i = 0; i < cloud.size(); ++i) {
    const Vec<D> x = cloud.x(i);
    phi[i] = 0.5 + x[0] - 2 * x[1] + 1.5 * x[0] * x[0] - x[0] * x[1] + 0.7 * x[1] * x[1] + (D == 3 ? x[2] * x[2] - x[1] * x[2] : 0.0);
  }
  const Eigen::VectorXd gx = both->second.apply(0, phi);
  double worst = 0;
  for (Index i = 0; i < cloud.size(); ++i) {
    const Vec<D> x = cloud.x(i);
    if ((x.array() < 3 * dx).any() || (x.array() > 1 - 3 * dx).any()) continue;
    worst = std::max(worst, std::abs(gx[i] - (1 + 3 * x[0] - x[1])));
  }
  EXPECT_LT(worst, 1e-9);
  // not one system: built apart
  EXPECT_FALSE(lap->buildWith(*reg.make<D>("QUADRATIC_GRADIENT", OperatorKind::Gradient), cloud, nl).has_value());
  EXPECT_FALSE(lap->buildWith(*reg.make<D>("FULL_INVERSE2_GRADIENT", OperatorKind::Gradient, {{"asymmetryTolerance", 0.5}}), cloud, nl).has_value());
  EXPECT_FALSE(reg.make<D>("PART_INVERSE2", OperatorKind::Laplacian)->buildWith(*grad, cloud, nl).has_value());
}

} // namespace

TEST(OneLocalSolve, FullInverse2WithItsGradientIsOneBuild2D) { checkJointBuild<2>(); }
TEST(OneLocalSolve, FullInverse2WithItsGradientIsOneBuild3D) { checkJointBuild<3>(); }
