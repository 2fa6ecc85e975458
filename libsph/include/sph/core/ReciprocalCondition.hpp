// Small fixed-size matrices of the operators (moment matrices, Taylor systems: 2x2 to 9x9): their inverse and
// their 1-norm reciprocal condition number,
//
//   rcond(A) = 1 / (|A|_1 |A^-1|_1),   |M|_1 = max_j sum_i |m_ij|   (largest column sum).
//
// smallInverse uses Eigen's closed form (cofactors over the determinant) up to 4x4 and partial-pivoting LU
// above. Both replace calls that cost more than the work at these sizes: Eigen's PartialPivLU::rcond() (Hager's
// estimator, Higham, Accuracy and Stability of Numerical Algorithms, 2nd ed., 2002, Algorithm 15.4) took 4 % of an
// ISPH cavity step, and PartialPivLU::inverse(), which goes through the general blocked triangular solve, 5 %
// (perf, 1 thread). The rcond is exact, so at most the estimate (which bounds |A^-1|_1 from below). A singular A
// gives an infinite or NaN inverse and an rcond of 0 or NaN, which every caller's test `rcond >= limit` rejects.
#pragma once
#include <Eigen/Core>
#include <Eigen/LU>

namespace sph {

template <class Matrix> Matrix smallInverse(const Matrix& A) {
  if constexpr (Matrix::RowsAtCompileTime != Eigen::Dynamic && Matrix::RowsAtCompileTime <= 4) return A.inverse();
  else return Eigen::PartialPivLU<Matrix>(A).inverse();
}

template <class Matrix> double reciprocalCondition(const Matrix& A, const Matrix& inverse) {
  return 1.0 / (A.cwiseAbs().colwise().sum().maxCoeff() * inverse.cwiseAbs().colwise().sum().maxCoeff());
}

} // namespace sph
