// reciprocalCondition: the 1-norm reciprocal condition number of a small fixed-size matrix,
//
//   rcond(A) = 1 / (|A|_1 |A^-1|_1),   |M|_1 = max_j sum_i |m_ij|   (largest column sum),
//
// computed exactly from A and its LU factors (A^-1 = n solves with the factors). The moment and Taylor matrices
// of the operators are 2x2 to 9x9, and for them Eigen's PartialPivLU::rcond(), Hager's estimator (Higham,
// Accuracy and Stability of Numerical Algorithms, 2nd ed., 2002, Algorithm 15.4), cost more than the exact value:
// it took 4 % of an ISPH cavity step (perf, 1 thread), as much as the stencil models' own solves. The estimate is
// a lower bound of |A^-1|_1, so the exact rcond is at most the estimate. A singular A gives 0 or NaN, which
// every caller's test `rcond >= limit` rejects.
#pragma once
#include <Eigen/Core>
#include <Eigen/LU>

namespace sph {

template <class Matrix> double reciprocalCondition(const Matrix& A, const Eigen::PartialPivLU<Matrix>& lu) {
  const Matrix inverse = lu.inverse();
  return 1.0 / (A.cwiseAbs().colwise().sum().maxCoeff() * inverse.cwiseAbs().colwise().sum().maxCoeff());
}

} // namespace sph
