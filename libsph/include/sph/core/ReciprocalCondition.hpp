// Small fixed-size matrices of the operators (moment matrices, Taylor systems: 2x2 to 9x9): their inverse and
// their 1-norm reciprocal condition number,
//
//   rcond(A) = 1 / (|A|_1 |A^-1|_1),   |M|_1 = max_j sum_i |m_ij|   (largest column sum).
//
// smallInverse uses Eigen's closed form (cofactors over the determinant) up to 4x4, and partial-pivoting LU
// solves for the columns of the identity above. Both helpers replace calls that cost more than the work at these
// sizes: Eigen's PartialPivLU::rcond() (Hager's estimator, Higham, Accuracy and Stability of Numerical Algorithms,
// 2nd ed., 2002, Algorithm 15.4) took 4 % of an ISPH cavity step, and PartialPivLU::inverse(), which goes through
// the general blocked triangular solve for a matrix right-hand side, 5 % (perf, 1 thread); LU column solves
// instead of the closed form made the cavity's stencil phase 1.3x slower. The rcond is exact, so at most the
// estimate (which bounds |A^-1|_1 from below). A matrix singular to working precision gets an infinite inverse
// and rcond 0 (see smallInverse), and every caller rejects rcond < limit (the smallest limit used is 1e-14).
#pragma once
#include <Eigen/Core>
#include <Eigen/LU>

#include <cmath>
#include <limits>

namespace sph {

template <class Matrix> Matrix smallInverse(const Matrix& A) {
  constexpr int n = Matrix::RowsAtCompileTime;
  if constexpr (n != Eigen::Dynamic && n <= 4) {
    // Closed form, unless det A is at the level of its own rounding error relative to Hadamard's bound
    // |det A| <= prod_i |a_i|: then A is singular to working precision, and the cofactors over the determinant
    // would be rounding noise over rounding noise (a finite inverse with rcond 0.04 for a rank-1 3x3).
    double hadamard = 1;
    for (int i = 0; i < n; ++i) hadamard *= A.row(i).norm();
    const double det = A.determinant();
    if (!(std::abs(det) > 64 * std::numeric_limits<double>::epsilon() * hadamard))
      return Matrix::Constant(std::numeric_limits<double>::infinity());
    return A.inverse();
  } else {
    const Eigen::PartialPivLU<Matrix> lu(A);
    Matrix inverse;
    for (Eigen::Index c = 0; c < A.cols(); ++c) inverse.col(c) = lu.solve(Matrix::Identity().col(c));
    return inverse;
  }
}

template <class Matrix> double reciprocalCondition(const Matrix& A, const Matrix& inverse) {
  if (!inverse.allFinite() || !A.allFinite()) return 0.0;
  return 1.0 / (A.cwiseAbs().colwise().sum().maxCoeff() * inverse.cwiseAbs().colwise().sum().maxCoeff());
}

} // namespace sph
