// The anisotropic diffusion matrix (sph/operators/AnisotropicDiffusion.hpp): the hessian form reproduces div(K grad
// phi) to round-off for quadratic phi and constant K on disordered interior rows (2D and 3D), and for a linear K with
// a quadratic-exact gradient (with the corrected gradient it is not: the negative control); the twoGradients form
// only on a lattice; constants are in the null space; masked rows are empty.
#include "sph/core/Lattice.hpp"
#include "sph/operators/AnisotropicDiffusion.hpp"
#include "sph/operators/Operator.hpp"

#include "../support/StaticRegistry.hpp"

#include <gtest/gtest.h>

using namespace sph;

namespace {

// phi = quadratic with every second derivative non-zero; K(x) = K0 + x-dependent part (scale 0: constant)
template <int D> struct Problem {
  double phi(const Vec<D>& x) const {
    double v = 0.3 + 0.7 * x[0] - 0.2 * x[1] + 1.1 * x[0] * x[0] - 0.6 * x[1] * x[1] + 0.9 * x[0] * x[1];
    if constexpr (D == 3) v += 0.4 * x[2] + 0.5 * x[2] * x[2] - 0.8 * x[1] * x[2] + 0.3 * x[2] * x[0];
    return v;
  }
  Eigen::Matrix<double, D, D> hessian() const {
    Eigen::Matrix<double, D, D> H;
    if constexpr (D == 2) H << 2.2, 0.9, 0.9, -1.2;
    else H << 2.2, 0.9, 0.3, 0.9, -1.2, -0.8, 0.3, -0.8, 1.0;
    return H;
  }
  Vec<D> gradient(const Vec<D>& x) const { return Vec<D>::Unit(0) * 0.7 - Vec<D>::Unit(1) * 0.2 + (D == 3 ? 0.4 : 0.0) * Vec<D>::Unit(D - 1) + hessian() * x; }
  double slope = 0; // K = K0 + slope * x_0 * K1
  Eigen::Matrix<double, D, D> K(const Vec<D>& x) const {
    Eigen::Matrix<double, D, D> K0 = Eigen::Matrix<double, D, D>::Identity(), K1 = Eigen::Matrix<double, D, D>::Identity();
    K0(0, 1) = K0(1, 0) = -0.4;
    K1(0, 1) = K1(1, 0) = 0.3;
    return K0 + slope * x[0] * K1;
  }
  Vec<D> divK() const { // d/dx_0 of column... (div K)_d = sum_e d_e K_de = slope * K1_d0
    Eigen::Matrix<double, D, D> K1 = Eigen::Matrix<double, D, D>::Identity();
    K1(0, 1) = K1(1, 0) = 0.3;
    return slope * K1.col(0);
  }
  double exact(const Vec<D>& x) const { return (K(x).cwiseProduct(hessian())).sum() + divK().dot(gradient(x)); }
};

template <int D>
double maxInteriorError(DiffusionForm form, const std::string& hessianModel, const std::string& gradientModel, double slope,
                        double eps) {
  const Index n = D == 2 ? 24 : 14;
  const double dx = 1.0 / double(n);
  const ParticleCloud<D> cloud = makeCubeLattice<D>(0.0, n, dx, eps, 7);
  Box<D> box;
  box.lo.setConstant(-1);
  box.hi.setConstant(2);
  const NeighbourList<D> nl = buildNeighbourList<D>(cloud, box, {KernelType::WendlandC2, 1.3 * dx, NeighbourBackend::CellList});
  const Registry& reg = staticRegistry();
  const Stencil g = reg.make<D>(gradientModel, OperatorKind::Gradient)->build(cloud, nl);
  const Stencil h = reg.make<D>(hessianModel, OperatorKind::Hessian)->build(cloud, nl);
  Problem<D> P;
  P.slope = slope;
  const int m = tensorComponents(D);
  Eigen::MatrixXd K(cloud.size(), m), divK(cloud.size(), D);
  Eigen::VectorXd phi(cloud.size()), one = Eigen::VectorXd::Ones(cloud.size());
  for (Index i = 0; i < cloud.size(); ++i) {
    const auto k = P.K(cloud.x(i));
    for (int d = 0; d < D; ++d)
      for (int e = d; e < D; ++e) K(i, tensorComponent(d, e, D)) = k(d, e);
    divK.row(i) = P.divK().transpose();
    phi[i] = P.phi(cloud.x(i));
  }
  std::vector<char> rows(size_t(cloud.size()), 1);
  rows[0] = 0;
  const DiffusionMatrix A = diffusionMatrix(form, &h, g, K, divK, D, rows);
  EXPECT_EQ(A.row(0).nonZeros(), 0) << "masked row";
  EXPECT_LT((A * one).cwiseAbs().maxCoeff(), 1e-9 / (dx * dx)) << "constants in the null space";
  const Eigen::VectorXd out = A * phi;
  double worst = 0, scale = 0;
  const double margin = (form == DiffusionForm::TwoGradients ? 5.5 : 3.0) * dx; // two rings for two gradients
  for (Index i = 0; i < cloud.size(); ++i) {
    const Vec<D> x = cloud.x(i);
    if ((x.array() < margin).any() || (x.array() > 1 - margin).any()) continue;
    worst = std::max(worst, std::abs(out[i] - P.exact(x)));
    scale = std::max(scale, std::abs(P.exact(x)));
  }
  return worst / scale;
}

} // namespace

TEST(AnisotropicDiffusion, ComponentOrderIsTheHessians) {
  EXPECT_EQ(tensorComponent(0, 1, 2), 2);
  EXPECT_EQ(tensorComponent(1, 0, 2), 2);
  EXPECT_EQ(tensorComponent(2, 2, 3), 2);
  EXPECT_EQ(tensorComponent(0, 1, 3), 3);
  EXPECT_EQ(tensorComponent(2, 1, 3), 4);
  EXPECT_EQ(tensorComponent(0, 2, 3), 5);
  const auto names = componentNames(OperatorKind::Hessian, 3);
  EXPECT_EQ(names[size_t(tensorComponent(1, 2, 3))], "dyz");
}

TEST(AnisotropicDiffusion, HessianFormExactForQuadraticsWithConstantK) {
  for (double eps : {0.0, 0.3}) {
    EXPECT_LT((maxInteriorError<2>(DiffusionForm::Hessian, "FULL_INVERSE2_HESSIAN", "CORRECTED_GRADIENT", 0, eps)), 1e-9) << eps;
    EXPECT_LT((maxInteriorError<3>(DiffusionForm::Hessian, "FULL_INVERSE2_HESSIAN", "CORRECTED_GRADIENT", 0, eps)), 1e-9) << eps;
  }
}

// Two corrected gradients are exact for quadratics on a lattice, where the corrected gradient of a quadratic is exact
// by symmetry; on a disordered cloud each gradient errs by O(h) phi'' and their composition by O(1): the baseline's
// inconsistency, measured here (relative error 0.8 at eps = 0.3).
TEST(AnisotropicDiffusion, TwoGradientsExactOnALatticeOnly) {
  EXPECT_LT((maxInteriorError<2>(DiffusionForm::TwoGradients, "FULL_INVERSE2_HESSIAN", "CORRECTED_GRADIENT", 0, 0.0)), 1e-9);
  EXPECT_LT((maxInteriorError<3>(DiffusionForm::TwoGradients, "FULL_INVERSE2_HESSIAN", "CORRECTED_GRADIENT", 0, 0.0)), 1e-9);
  EXPECT_GT((maxInteriorError<2>(DiffusionForm::TwoGradients, "FULL_INVERSE2_HESSIAN", "CORRECTED_GRADIENT", 0, 0.3)), 0.1);
}

TEST(AnisotropicDiffusion, HessianFormWithVariableKNeedsAQuadraticExactGradient) {
  EXPECT_LT((maxInteriorError<2>(DiffusionForm::Hessian, "FULL_INVERSE2_HESSIAN", "QUADRATIC_GRADIENT", 1.5, 0.3)), 1e-9);
  EXPECT_LT((maxInteriorError<3>(DiffusionForm::Hessian, "FULL_INVERSE2_HESSIAN", "QUADRATIC_GRADIENT", 1.5, 0.3)), 1e-9);
  // negative control: the corrected gradient is exact for linear fields only, so (div K) . grad phi is not
  EXPECT_GT((maxInteriorError<2>(DiffusionForm::Hessian, "FULL_INVERSE2_HESSIAN", "CORRECTED_GRADIENT", 1.5, 0.3)), 1e-4);
}

TEST(AnisotropicDiffusion, DoubleContraction) {
  const std::vector<double> K{0.6, 0.6, -0.4};
  const std::vector<Eigen::VectorXd> H{Eigen::VectorXd::Constant(1, 2.0), Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 0.5)};
  EXPECT_DOUBLE_EQ(doubleContraction(K, H, 2)[0], 0.6 * 2.0 - 0.6 * 1.0 + 2 * -0.4 * 0.5);
}
