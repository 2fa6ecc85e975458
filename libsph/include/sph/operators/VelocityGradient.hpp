// The velocity gradient by a gradient stencil, and the squared strain rate S:S, S = (grad u + grad u^T) / 2: what
// the shift's strain speed (sph/solver/modules/Shifting.cpp) and the energy budget's viscous dissipation
// (IsphSolver.cpp) read.
#pragma once
#include "sph/operators/Stencil.hpp"

#include <Eigen/Core>
#include <vector>

namespace sph {

// g[a * D + c] = d u_a / d x_c at every particle, u an N x D field, by the gradient stencil's components c.
template <int D, class Field> std::vector<Eigen::VectorXd> velocityGradient(const Stencil& gradient, const Field& u) {
  std::vector<Eigen::VectorXd> g(size_t(D * D));
  for (int a = 0; a < D; ++a)
    for (int c = 0; c < D; ++c) g[size_t(a * D + c)] = gradient.apply(c, u.col(a));
  return g;
}

// S_i:S_i from velocityGradient's g at particle i.
template <int D> double strainRateSquared(const std::vector<Eigen::VectorXd>& g, Index i) {
  double ss = 0;
  for (int a = 0; a < D; ++a)
    for (int c = 0; c < D; ++c) {
      const double S = 0.5 * (g[size_t(a * D + c)][i] + g[size_t(c * D + a)][i]);
      ss += S * S;
    }
  return ss;
}

} // namespace sph
