// TaylorSystem gather and the guarded solve (see sph/operators/TaylorSystem.hpp).
#include "sph/operators/TaylorSystem.hpp"
#include "sph/core/ReciprocalCondition.hpp"
#include "sph/operators/CorrectionMatrix.hpp"

#include <Eigen/LU>
#include <Eigen/QR>

namespace sph {

namespace {
template <int D> inline void monomials(const Vec<D>& r, Eigen::Ref<Eigen::Matrix<double, D*(D + 1) / 2, 1>> m) {
  if constexpr (D == 2) {
    m << r[0] * r[0], r[1] * r[1], r[0] * r[1];
  } else {
    m << r[0] * r[0], r[1] * r[1], r[2] * r[2], r[0] * r[1], r[1] * r[2], r[2] * r[0];
  }
}
} // namespace

template <int D> bool TaylorSystem<D>::gather(Index i, const ParticleCloud<D>& cloud, const NeighbourList<D>& nl) {
  n = nl.count(i);
  const Index b = nl.begin(i);
  const size_t per = size_t(2 * D + 2 * M + 3);
  if (buffer.size() < per * size_t(n)) buffer.resize(per * size_t(std::max<Index>(n, 32)) * 2);
  double* at = buffer.data();
  auto take = [&](Index count) { double* p0 = at; at += count; return p0; };
  new (&gt) Cols<D>(take(D * n), D, n);
  new (&r) Cols<D>(take(D * n), D, n);
  new (&q) Cols<M>(take(M * n), M, n);
  new (&p) Cols<M>(take(M * n), M, n);
  new (&V) Col(take(n), n);
  new (&Wseed) Col(take(n), n);
  new (&Wsymmetric) Col(take(n), n);
  r = nl.rij.middleCols(b, n);
  for (Index k = 0; k < n; ++k) V[k] = cloud.volume[nl.neighbour[size_t(b + k)]];
  const bool ok = correctionMatrix<D>(i, cloud, nl, L, momentRcond);
  for (Index k = 0; k < n; ++k) gt.col(k).noalias() = L * nl.gradW(b + k);
  c.setZero();
  for (Index k = 0; k < n; ++k) {
    monomials<D>(r.col(k), q.col(k));
    c.noalias() += V[k] * gt.col(k) * q.col(k).transpose();
    const double invR2 = 1.0 / r.col(k).squaredNorm(); // one division per pair, no square root
    Wseed[k] = V[k] * r.col(k).dot(gt.col(k)) * (invR2 * invR2);
    Wsymmetric[k] = V[k] * r.col(k).dot(nl.gradW(b + k)) * invR2;
  }
  for (Index k = 0; k < n; ++k) p.col(k).noalias() = q.col(k) - c.transpose() * r.col(k);
  return ok;
}

template <int D>
bool correctionMatrix(Index i, const ParticleCloud<D>& cloud, const NeighbourList<D>& nl, Mat<D>& L, double& rcond) {
  const Mat<D> moment = momentMatrix<D>(i, cloud, nl);
  const Mat<D> inverse = smallInverse(moment);
  rcond = nl.count(i) > 0 ? reciprocalCondition(moment, inverse) : 0.0;
  if (rcond > 1e-10 && std::isfinite(rcond)) {
    L = inverse;
    return true;
  }
  L = moment.completeOrthogonalDecomposition().pseudoInverse();
  if (!L.allFinite()) L.setZero();
  return false;
}
template bool correctionMatrix<2>(Index, const ParticleCloud<2>&, const NeighbourList<2>&, Mat<2>&, double&);
template bool correctionMatrix<3>(Index, const ParticleCloud<3>&, const NeighbourList<3>&, Mat<3>&, double&);

template struct TaylorSystem<2>;
template struct TaylorSystem<3>;

} // namespace sph
