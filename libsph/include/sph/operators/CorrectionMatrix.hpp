// The kernel-gradient correction of the seed (eqs. 1-2; Bonet & Lok 1999, Randles & Libersky 1996):
//   L_i = [sum_j V_j grad w_ij (x) r_ij]^-1,   g~w_ij = L_i grad w_ij,   so  sum_j V_j g~w_ij (x) r_ij = I exactly
// and <grad phi>_i = sum_j V_j (phi_j - phi_i) g~w_ij is exact for every linear phi.
// When the moment matrix is singular (fewer than D non-collinear neighbours) its pseudo-inverse is used and
// false is returned, so callers can count the row as ill-conditioned.
#pragma once
#include "sph/neighbours/NeighbourList.hpp"

namespace sph {

// The moment matrix B_i = sum_j V_j grad w_ij (x) r_ij that the correction inverts (and whose smallest eigenvalue
// is the support fullness of SupportShape.hpp).
template <int D> Mat<D> momentMatrix(Index i, const ParticleCloud<D>& cloud, const NeighbourList<D>& nl) {
  Mat<D> moment = Mat<D>::Zero();
  for (Index p = nl.begin(i); p < nl.end(i); ++p)
    moment.noalias() += cloud.volume[nl.neighbour[size_t(p)]] * nl.gradW(p) * nl.rij.col(p).transpose();
  return moment;
}

template <int D>
bool correctionMatrix(Index i, const ParticleCloud<D>& cloud, const NeighbourList<D>& nl, Mat<D>& L, double& rcond);

// Row i of the corrected gradient, out(d, k) = V_j (L_i grad w_ij)_d for the row's k-th pair (j its neighbour):
// CORRECTED_GRADIENT's row, and the fallback of models that need more neighbours (QUADRATIC_GRADIENT). Row is
// any writable (component, pair) view with size(), e.g. sph::StencilRow. Returns what correctionMatrix returns.
template <int D, class Row>
bool correctedGradientRow(Index i, const ParticleCloud<D>& cloud, const NeighbourList<D>& nl, Row& out, double& rcond) {
  Mat<D> L;
  const bool ok = correctionMatrix<D>(i, cloud, nl, L, rcond);
  for (Index k = 0; k < out.size(); ++k) {
    const Index p = nl.begin(i) + k;
    const Vec<D> g = cloud.volume[nl.neighbour[size_t(p)]] * (L * nl.gradW(p));
    for (int d = 0; d < D; ++d) out(d, k) = g[d];
  }
  return ok;
}

} // namespace sph
