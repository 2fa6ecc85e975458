// The shape of particle i's kernel support, two indicators of whether a second-order stencil's cubic error cancels
// there (it does on a full, point-symmetric support). EDGE_CUBIC (plugins/laplacian/cubic) chooses each row's
// stencil with them, and sphVerify --points finds a cloud's edge with the first.
//
// supportFullness: how complete the support is, as the smallest eigenvalue of the (symmetrised) moment matrix that
// the corrected gradient inverts (CorrectionMatrix.hpp),
//
//   B_i = sum_j V_j grad w_ij (x) r_ij,   fullness_i = lambda_min((B_i + B_i^T) / 2),
//
// the free-surface indicator of Marrone et al. (J. Comput. Phys. 229, 2010). B_i tends to the identity on a full
// support, so fullness is 1 in the interior of a regular lattice; where part of the support is missing it drops
// in the direction of the missing part, to about 0.5 on a straight edge. Measured with Wendland C2, h = 1.3 dx on
// the n = 160 lattice: edge row 0.49, second row 0.91, interior 0.97; with disorder eps = 0.2 the edge row lies
// in 0.20-0.62 and the interior in 0.71-1.09; with eps = 0.45 the two overlap (edge 0.09-0.77, interior 0.37-1.2).
//
// supportAsymmetry: how far the support is from point symmetry,
//
//   asymmetry_i = h |sum_j V_j grad w_ij|,
//
// the kernel-gradient estimate of grad 1 made dimensionless. It is 0 in the interior of a regular lattice (0.045 on
// the second row from its edge, 0.59 on the edge row) and grows with disorder: median 0.15, up to 0.55 at eps = 0.2.
#pragma once
#include "sph/operators/CorrectionMatrix.hpp"

#include <Eigen/Eigenvalues>

namespace sph {

// The fullness below which a particle is at an edge: between the edge row (at most 0.62) and the interior (at
// least 0.71) of the measurements above at eps <= 0.2.
inline constexpr double kEdgeFullness = 0.65;

template <int D> double supportFullness(Index i, const ParticleCloud<D>& cloud, const NeighbourList<D>& nl) {
  const Mat<D> B = momentMatrix<D>(i, cloud, nl);
  const Mat<D> S = 0.5 * (B + B.transpose());
  if constexpr (D == 2) {
    const double mean = 0.5 * (S(0, 0) + S(1, 1)), half = 0.5 * (S(0, 0) - S(1, 1));
    return mean - std::sqrt(half * half + S(0, 1) * S(0, 1));
  } else {
    Eigen::SelfAdjointEigenSolver<Mat<D>> eig;
    eig.computeDirect(S, Eigen::EigenvaluesOnly);
    return eig.eigenvalues()[0];
  }
}

template <int D> double supportAsymmetry(Index i, const ParticleCloud<D>& cloud, const NeighbourList<D>& nl) {
  Vec<D> s = Vec<D>::Zero();
  for (Index p = nl.begin(i); p < nl.end(i); ++p) s.noalias() += cloud.volume[nl.neighbour[size_t(p)]] * nl.gradW(p);
  return nl.h * s.norm();
}

} // namespace sph
