// Kernels: unit integral (radial quadrature), derivative against finite differences, and the first-moment
// condition sum_j V_j grad w_ij (x) r_ij -> +I on a fine lattice, in 2D and 3D.
#include "sph/kernels/Kernels.hpp"
#include "sph/neighbours/NeighbourList.hpp"

#include <gtest/gtest.h>

using namespace sph;

namespace {
template <class K, int D> double radialIntegral() {
  KernelEval<K, D> k(0.7);
  const int m = 200000;
  const double R = k.radius(), dr = R / m;
  double s = 0;
  for (int i = 0; i < m; ++i) {
    const double r = (i + 0.5) * dr;
    s += k.W(r) * (D == 2 ? 2 * std::numbers::pi * r : 4 * std::numbers::pi * r * r) * dr;
  }
  return s;
}
template <class K> void checkDerivative() {
  for (double q = 0.05; q < K::support; q += 0.0731) {
    const double e = 1e-6, fd = (K::f(q + e) - K::f(q - e)) / (2 * e);
    EXPECT_NEAR(K::df(q), fd, 1e-6) << K::name << " q=" << q;
  }
}
template <int D> Mat<D> momentOnLattice(KernelType kt) {
  const int n = D == 2 ? 40 : 16;
  const double dx = 1.0 / n;
  ParticleCloud<D> c(Index(std::pow(n, D)));
  for (Index i = 0; i < c.size(); ++i) {
    Index r = i;
    Vec<D> x;
    for (int d = 0; d < D; ++d) { x[d] = (double(r % n) + 0.5) * dx; r /= n; }
    c.setX(i, x);
    c.volume[i] = std::pow(dx, D);
  }
  Box<D> box;
  box.periodic.fill(true);
  NeighbourSettings s{kt, 2.0 * dx, NeighbourBackend::CellList};
  auto nl = buildNeighbourList<D>(c, box, s);
  Mat<D> m = Mat<D>::Zero();
  for (Index p = nl.begin(0); p < nl.end(0); ++p) m += c.volume[nl.neighbour[p]] * nl.gradW(p) * nl.rij.col(p).transpose();
  return m;
}
} // namespace

TEST(Kernels, UnitIntegral2D) {
  EXPECT_NEAR((radialIntegral<CubicSpline, 2>()), 1.0, 1e-8);
  EXPECT_NEAR((radialIntegral<QuinticSpline, 2>()), 1.0, 1e-8);
  EXPECT_NEAR((radialIntegral<WendlandC2, 2>()), 1.0, 1e-8);
  EXPECT_NEAR((radialIntegral<WendlandC4, 2>()), 1.0, 1e-8);
}
TEST(Kernels, UnitIntegral3D) {
  EXPECT_NEAR((radialIntegral<CubicSpline, 3>()), 1.0, 1e-8);
  EXPECT_NEAR((radialIntegral<QuinticSpline, 3>()), 1.0, 1e-8);
  EXPECT_NEAR((radialIntegral<WendlandC2, 3>()), 1.0, 1e-8);
  EXPECT_NEAR((radialIntegral<WendlandC4, 3>()), 1.0, 1e-8);
}
TEST(Kernels, DerivativeMatchesFiniteDifference) {
  checkDerivative<CubicSpline>();
  checkDerivative<QuinticSpline>();
  checkDerivative<WendlandC2>();
  checkDerivative<WendlandC4>();
}
TEST(Kernels, FirstMomentIsIdentityOnLattice2D) {
  for (auto kt : {KernelType::CubicSpline, KernelType::QuinticSpline, KernelType::WendlandC2, KernelType::WendlandC4}) {
    Mat<2> m = momentOnLattice<2>(kt);
    EXPECT_LT((m - Mat<2>::Identity()).norm(), 0.02) << int(kt) << "\n" << m;
  }
}
TEST(Kernels, FirstMomentIsIdentityOnLattice3D) {
  for (auto kt : {KernelType::CubicSpline, KernelType::QuinticSpline, KernelType::WendlandC2, KernelType::WendlandC4}) {
    Mat<3> m = momentOnLattice<3>(kt);
    EXPECT_LT((m - Mat<3>::Identity()).norm(), 0.05) << int(kt) << "\n" << m;
  }
}
