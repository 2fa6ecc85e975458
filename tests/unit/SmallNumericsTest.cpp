// The two small numerical helpers of the sparse kernels: interleavedSum (sph/core/InterleavedSum.hpp) and
// smallInverse and reciprocalCondition (sph/core/ReciprocalCondition.hpp).
#include "sph/core/InterleavedSum.hpp"
#include "sph/core/ReciprocalCondition.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

namespace {

TEST(InterleavedSum, IsExactOnIntegersForEveryLengthAndGroupsByResidueModFour) {
  for (int len = 0; len <= 11; ++len) {
    const double s = sph::interleavedSum(0, len, [](int q) { return double(q + 1); });
    EXPECT_EQ(s, len * (len + 1) / 2.0) << len;
  }
  // The grouping is (s0 + s1) + (s2 + s3), s_m over q = m (mod 4), and with terms of very different size the
  // order shows: here s0 + s1 = 1e16 + 1 and s2 + s3 = -1e16 + 1 each lose their 1 (the spacing of doubles at
  // 1e16 is 2), so the sum is 0, where left-to-right summation gives 1.
  const std::vector<double> v{1e16, 1.0, -1e16, 1.0};
  const double s = sph::interleavedSum(0, 4, [&](int q) { return v[size_t(q)]; });
  EXPECT_EQ(s, 0.0);
  double sequential = 0;
  for (double x : v) sequential += x;
  EXPECT_NE(s, sequential); // control: the interleaved order is not the sequential one
}

TEST(ReciprocalCondition, IsTheExactOneNormValueAndRejectsSingularMatrices) {
  Eigen::Matrix2d A;
  A << 1, 2, 3, 4; // |A|_1 = 6, A^-1 = [-2 1; 1.5 -0.5], |A^-1|_1 = 3.5
  EXPECT_NEAR(sph::reciprocalCondition(A, sph::smallInverse(A)), 1.0 / 21.0, 1e-15);
  const Eigen::Matrix3d D = Eigen::Vector3d(1.0, 1e-3, 2.0).asDiagonal();
  EXPECT_NEAR(sph::reciprocalCondition(D, sph::smallInverse(D)), 0.5e-3, 1e-18);
  Eigen::Matrix2d S;
  S << 1, 2, 2, 4; // singular: every caller's test rcond >= limit must fail
  const double rs = sph::reciprocalCondition(S, sph::smallInverse(S));
  EXPECT_FALSE(rs >= 1e-14) << rs;
  EXPECT_FALSE(sph::reciprocalCondition(Eigen::Matrix2d::Zero().eval(), sph::smallInverse(Eigen::Matrix2d::Zero().eval())) >= 1e-14);
  // A rank-1 3x3 (a mirror point with one source particle), in rounding: the plain closed-form inverse gave
  // rcond 0.044 here (noise over noise).
  const Eigen::Vector3d v(1.0, 0.3, -0.2);
  const Eigen::Matrix3d R = 2.8e-8 * v * v.transpose();
  EXPECT_LT(sph::reciprocalCondition(R, sph::smallInverse(R)), 1e-12);
  // ...while a nearly singular but well-defined matrix keeps its exact value: diag(1, 1, 1e-12) has rcond 1e-12.
  const Eigen::Matrix3d N = Eigen::Vector3d(1.0, 1.0, 1e-12).asDiagonal();
  EXPECT_NEAR(sph::reciprocalCondition(N, sph::smallInverse(N)), 1e-12, 1e-24);
}

TEST(SmallInverse, InvertsSmallAndLargerFixedSizeMatrices) {
  Eigen::Matrix3d A3;
  A3 << 4, 1, 0.5, -1, 3, 0.25, 0.5, 2, 5;
  EXPECT_LT((sph::smallInverse(A3) * A3 - Eigen::Matrix3d::Identity()).norm(), 1e-14);
  Eigen::Matrix<double, 6, 6> A6 = Eigen::Matrix<double, 6, 6>::Identity() * 4.0;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      if (i != j) A6(i, j) = 0.1 * (i + 1) - 0.05 * j;
  EXPECT_LT((sph::smallInverse(A6) * A6 - Eigen::Matrix<double, 6, 6>::Identity()).norm(), 1e-14);
}

} // namespace
