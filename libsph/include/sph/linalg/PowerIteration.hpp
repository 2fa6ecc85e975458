// PowerIteration: the dominant eigenvalue of a linear map known only by its action, v_{k+1} = A v_k / |A v_k|,
// lambda_k = v_k . A v_k (the Rayleigh quotient of the normalised iterate; von Mises 1929, Golub & Van Loan,
// Matrix Computations, 4th ed., sec. 8.2.1). It converges to the eigenvalue of largest modulus at the rate
// |lambda_2 / lambda_1|, and for a real dominant eigenvalue keeps its sign (an alternating mode gives lambda < 0).
//
// `restrict` projects each iterate onto the subspace of interest (e.g. zero-mean fluid values), so that a known
// null space or a frozen part does not take over. The start vector is deterministic (a fixed sine), so two runs
// give the same estimate.
#pragma once
#include "sph/core/Types.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace sph {

struct DominantEigen {
  double value = 0;       // the Rayleigh quotient at the last iterate
  Eigen::VectorXd vector; // the last normalised iterate
};

template <class Apply, class Restrict>
DominantEigen powerIteration(Index n, const Apply& apply, const Restrict& restrict, int iterations) {
  DominantEigen out;
  Eigen::VectorXd v(n);
  for (Index i = 0; i < n; ++i) v[i] = std::sin(1.7 * double(i) + 0.3);
  restrict(v);
  if (v.norm() == 0) return out;
  v.normalize();
  for (int k = 0; k < iterations; ++k) {
    Eigen::VectorXd y = apply(v);
    restrict(y);
    out.value = v.dot(y);
    const double norm = y.norm();
    if (!(norm > 0) || !std::isfinite(norm)) break;
    v = y / norm;
  }
  out.vector = std::move(v);
  return out;
}

} // namespace sph
