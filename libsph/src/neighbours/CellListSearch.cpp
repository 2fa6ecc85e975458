// Cell-linked-list search (see sph/neighbours/CellListSearch.hpp).
#include "sph/neighbours/CellListSearch.hpp"

#include <algorithm>
#include <cmath>

namespace sph {

template <int D>
CellListSearch<D>::CellListSearch(const ParticleCloud<D>& cloud, const Box<D>& box, double radius)
    : cloud_(cloud), box_(box), radius_(radius), radius2_(radius * radius) {
  const Index n = cloud.size();
  Vec<D> lo, hi;
  for (int k = 0; k < D; ++k) {
    if (box.periodic[k]) {
      lo[k] = box.lo[k];
      hi[k] = box.hi[k];
    } else if (n > 0) {
      lo[k] = cloud.position.col(k).minCoeff();
      hi[k] = cloud.position.col(k).maxCoeff();
    } else {
      lo[k] = 0;
      hi[k] = 1;
    }
  }
  origin_ = lo;
  Index total = 1;
  for (int k = 0; k < D; ++k) {
    const double side = radius / kReach, L = std::max(hi[k] - lo[k], side);
    ncell_[k] = std::max(1, int(std::floor(L / side)));
    if (box.periodic[k]) cellSize_[k] = L / ncell_[k];
    else { ncell_[k] += 1; cellSize_[k] = side; } // one spare cell for the upper edge
    total *= ncell_[k];
  }
  SPH_CHECK(total < (Index(1) << 31), "cell grid too large (" << total << " cells for support radius " << radius << ")");
  std::vector<int> cellId(static_cast<size_t>(n));
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    auto c = cellOf(cloud.x(i));
    Index id = 0;
    for (int k = D - 1; k >= 0; --k) id = id * ncell_[k] + c[k];
    cellId[size_t(i)] = int(id);
  }
  cellStart_.assign(static_cast<size_t>(total) + 1, 0);
  for (Index i = 0; i < n; ++i) ++cellStart_[size_t(cellId[size_t(i)]) + 1];
  for (size_t c = 0; c < size_t(total); ++c) cellStart_[c + 1] += cellStart_[c];
  cellParticles_.resize(size_t(n));
  std::vector<Index> fill(cellStart_.begin(), cellStart_.end() - 1);
  for (Index i = 0; i < n; ++i) cellParticles_[size_t(fill[size_t(cellId[size_t(i)])]++)] = int(i);
  cellPositions_.resize(size_t(n) * D);
#pragma omp parallel for schedule(static)
  for (Index p = 0; p < n; ++p)
    for (int k = 0; k < D; ++k) cellPositions_[size_t(p) * D + size_t(k)] = cloud.position(cellParticles_[size_t(p)], k);
  for (int k = 0; k < D; ++k) anyPeriodic_ |= box.periodic[k];
}

template <int D> Eigen::Matrix<int, D, 1> CellListSearch<D>::cellOf(const Vec<D>& x) const {
  Eigen::Matrix<int, D, 1> c;
  for (int k = 0; k < D; ++k) {
    double t = (x[k] - origin_[k]) / cellSize_[k];
    if (box_.periodic[k]) {
      int ci = int(std::floor(t));
      ci %= ncell_[k];
      if (ci < 0) ci += ncell_[k];
      c[k] = ci;
    } else {
      c[k] = std::clamp(int(std::floor(t)), 0, ncell_[k] - 1);
    }
  }
  return c;
}

template <int D> template <class F> void CellListSearch<D>::forEachRun(const Vec<D>& xi, F take) const {
  const auto c = cellOf(xi);
  // Neighbouring cell coordinates per direction, wrapped and de-duplicated.
  std::array<std::array<int, 2 * kReach + 1>, D> nb{};
  std::array<int, D> nn{};
  for (int k = 0; k < D; ++k) {
    int m = 0;
    for (int o = -kReach; o <= kReach; ++o) {
      int ck = c[k] + o;
      if (box_.periodic[k]) ck = (ck % ncell_[k] + ncell_[k]) % ncell_[k];
      else if (ck < 0 || ck >= ncell_[k]) continue;
      bool seen = false;
      for (int q = 0; q < m; ++q) seen |= nb[k][q] == ck;
      if (!seen) nb[k][m++] = ck;
    }
    nn[k] = m;
  }
  // Runs of consecutive x cells: [first, last] each.
  std::array<std::array<int, 2>, 2 * kReach + 1> run{};
  int runs = 0;
  for (int q = 0; q < nn[0]; ++q) {
    if (runs > 0 && nb[0][q] == run[size_t(runs - 1)][1] + 1) ++run[size_t(runs - 1)][1];
    else run[size_t(runs++)] = {nb[0][q], nb[0][q]};
  }
  std::array<int, D> idx{}; // over the directions above x
  while (true) {
    Index base = 0;
    for (int k = D - 1; k >= 1; --k) base = base * ncell_[k] + nb[k][idx[k]];
    base *= ncell_[0];
    for (int q = 0; q < runs; ++q)
      take(cellStart_[size_t(base + run[size_t(q)][0])], cellStart_[size_t(base + run[size_t(q)][1]) + 1]);
    int k = 1;
    while (k < D && ++idx[k] == nn[k]) idx[k++] = 0;
    if (k >= D) break;
  }
}

template <int D> inline Vec<D> CellListSearch<D>::separation(const Vec<D>& xi, Index p) const {
  const Eigen::Map<const Vec<D>> xj(&cellPositions_[size_t(p) * D]);
  return anyPeriodic_ ? minimumImage<D>(xi, xj, box_) : Vec<D>(xj - xi);
}

template <int D> void CellListSearch<D>::queryPoint(const Vec<D>& xi, std::vector<PairCandidate<D>>& out, Index i) const {
  forEachRun(xi, [&](Index begin, Index end) {
    for (Index p = begin; p < end; ++p) {
      const Vec<D> d = separation(xi, p);
      if (d.squaredNorm() < radius2_) {
        const int j = cellParticles_[size_t(p)];
        if (j != i) out.push_back({j, d});
      }
    }
  });
}

template <int D> void CellListSearch<D>::queryIndices(Index i, std::vector<int>& out) const {
  const Vec<D> xi = cloud_.x(i);
  forEachRun(xi, [&](Index begin, Index end) {
    size_t k = out.size();
    out.resize(k + size_t(end - begin));
    int* o = out.data();
    for (Index p = begin; p < end; ++p) {
      const int j = cellParticles_[size_t(p)];
      o[k] = j;
      k += size_t((separation(xi, p).squaredNorm() < radius2_) & (j != i));
    }
    out.resize(k);
  });
}

template class CellListSearch<2>;
template class CellListSearch<3>;

} // namespace sph
