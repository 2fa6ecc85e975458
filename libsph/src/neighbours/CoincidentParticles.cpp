// Coincident-particle search on a sorted cell grid (see sph/neighbours/CoincidentParticles.hpp).
#include "sph/neighbours/CoincidentParticles.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace sph {

namespace {

template <int D> using CellKey = std::array<std::int64_t, D>;

} // namespace

template <int D>
std::vector<CoincidentPair> findCoincidentParticles(const std::vector<Vec<D>>& positions, const Box<D>& box,
                                                    double tolerance, size_t maxPairs) {
  std::vector<CoincidentPair> out;
  if (positions.size() < 2 || !(tolerance > 0) || !std::isfinite(tolerance) || maxPairs == 0) return out;

  // Wrap periodic directions into [lo, lo + L); collect the finite particles and their bounding box.
  std::vector<Index> ids;
  std::vector<Vec<D>> x;
  ids.reserve(positions.size());
  x.reserve(positions.size());
  Vec<D> lo = Vec<D>::Constant(INFINITY), hi = Vec<D>::Constant(-INFINITY);
  for (size_t i = 0; i < positions.size(); ++i) {
    Vec<D> p = positions[i];
    if (!p.allFinite()) continue;
    for (int k = 0; k < D; ++k)
      if (box.periodic[size_t(k)]) {
        const double L = box.hi[k] - box.lo[k];
        if (L > 0 && std::isfinite(L)) p[k] -= L * std::floor((p[k] - box.lo[k]) / L);
      }
    ids.push_back(Index(i));
    x.push_back(p);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const size_t n = x.size();
  if (n < 2) return out;

  // Cell width: about the mean spacing of the cloud, never below 2 tolerances, and coarse enough that every
  // cell index fits in 64 bits.
  const Vec<D> extent = hi - lo;
  double volume = 1;
  int spanned = 0;
  for (int k = 0; k < D; ++k)
    if (extent[k] > 0) {
      volume *= extent[k];
      ++spanned;
    }
  double cell = spanned > 0 ? std::pow(volume / double(n), 1.0 / spanned) : 0.0;
  if (!std::isfinite(cell)) cell = 0;
  cell = std::max({cell, 2 * tolerance, extent.maxCoeff() * 1e-15});
  if (!(cell > 0) || !std::isfinite(cell)) return out;

  auto keyOf = [&](const Vec<D>& p) {
    CellKey<D> key;
    for (int k = 0; k < D; ++k) // clamped: an image far outside the cloud falls in an empty cell
      key[size_t(k)] = std::int64_t(std::clamp(std::floor((p[k] - lo[k]) / cell), -1e18, 1e18));
    return key;
  };
  std::vector<std::pair<CellKey<D>, Index>> sorted(n);
  for (size_t i = 0; i < n; ++i) sorted[i] = {keyOf(x[i]), Index(i)};
  std::sort(sorted.begin(), sorted.end());

  std::vector<Index> partner(n, -1); // per particle: lowest-index coincident particle of lower index
  std::vector<double> partnerDistance(n, 0.0);
  auto record = [&](size_t a, size_t b, double d) {
    const size_t later = std::max(a, b), earlier = std::min(a, b);
    if (partner[later] < 0 || Index(earlier) < partner[later]) {
      partner[later] = Index(earlier);
      partnerDistance[later] = d;
    }
  };
  // Compare particle i, seen at point q (its position or a periodic image), with the particles of the cells
  // within `tolerance` of q.
  auto query = [&](size_t i, const Vec<D>& q) {
    const CellKey<D> base = keyOf(q);
    std::array<std::array<int, 3>, D> offsets{};
    std::array<int, D> count{};
    for (int k = 0; k < D; ++k) {
      const double cellLo = lo[k] + double(base[size_t(k)]) * cell;
      int m = 0;
      offsets[size_t(k)][size_t(m++)] = 0;
      if (q[k] - cellLo < tolerance) offsets[size_t(k)][size_t(m++)] = -1;
      if (cellLo + cell - q[k] < tolerance) offsets[size_t(k)][size_t(m++)] = 1;
      count[size_t(k)] = m;
    }
    std::array<int, D> idx{};
    while (true) {
      CellKey<D> key = base;
      for (int k = 0; k < D; ++k) key[size_t(k)] += offsets[size_t(k)][size_t(idx[size_t(k)])];
      const auto first = std::lower_bound(sorted.begin(), sorted.end(), std::make_pair(key, Index(-1)));
      for (auto it = first; it != sorted.end() && it->first == key; ++it) {
        const size_t j = size_t(it->second);
        if (j == i) continue;
        const double d = (x[j] - q).norm();
        if (d < tolerance) record(i, j, d);
      }
      int k = 0;
      while (k < D && ++idx[size_t(k)] == count[size_t(k)]) idx[size_t(k++)] = 0;
      if (k == D) break;
    }
  };
  // Periodic images: a shift of -L, 0 or +L per periodic direction, for particles within `tolerance` of a face.
  for (size_t i = 0; i < n; ++i) {
    std::array<std::array<double, 2>, D> shifts{};
    std::array<int, D> count{};
    for (int k = 0; k < D; ++k) {
      const double L = box.hi[k] - box.lo[k];
      int m = 0;
      shifts[size_t(k)][size_t(m++)] = 0;
      if (box.periodic[size_t(k)] && L > 0 && std::isfinite(L)) {
        if (x[i][k] - box.lo[k] < tolerance) shifts[size_t(k)][size_t(m++)] = L;
        else if (box.lo[k] + L - x[i][k] < tolerance) shifts[size_t(k)][size_t(m++)] = -L;
      }
      count[size_t(k)] = m;
    }
    std::array<int, D> idx{};
    while (true) {
      Vec<D> image = x[i];
      for (int k = 0; k < D; ++k) image[k] += shifts[size_t(k)][size_t(idx[size_t(k)])];
      query(i, image);
      int k = 0;
      while (k < D && ++idx[size_t(k)] == count[size_t(k)]) idx[size_t(k++)] = 0;
      if (k == D) break;
    }
  }
  for (size_t i = 0; i < n && out.size() < maxPairs; ++i)
    if (partner[i] >= 0) out.push_back({ids[size_t(partner[i])], ids[i], partnerDistance[i]});
  return out;
}

template std::vector<CoincidentPair> findCoincidentParticles<2>(const std::vector<Vec<2>>&, const Box<2>&, double, size_t);
template std::vector<CoincidentPair> findCoincidentParticles<3>(const std::vector<Vec<3>>&, const Box<3>&, double, size_t);

} // namespace sph
