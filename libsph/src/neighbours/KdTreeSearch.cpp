// nanoflann KD-tree search (see sph/neighbours/KdTreeSearch.hpp).
#include "sph/neighbours/KdTreeSearch.hpp"

#include <nanoflann.hpp>

namespace sph {

template <int D> struct KdTreeSearch<D>::Impl {
  // Points: the particles followed by periodic images; owner maps an image back to its particle.
  std::vector<Vec<D>> pts;
  std::vector<int> owner;
  const ParticleCloud<D>* cloud;
  Box<D> box;
  double radius2;
  double reach2; // tree search radius^2: a hair above radius^2, candidates are then tested exactly

  size_t kdtree_get_point_count() const { return pts.size(); }
  double kdtree_get_pt(size_t i, size_t k) const { return pts[i][int(k)]; }
  template <class B> bool kdtree_get_bbox(B&) const { return false; }

  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Impl>, Impl, D, size_t>;
  std::unique_ptr<Tree> tree;
};

template <int D>
KdTreeSearch<D>::KdTreeSearch(const ParticleCloud<D>& cloud, const Box<D>& box, double radius)
    : impl_(std::make_unique<Impl>()) {
  auto& m = *impl_;
  m.cloud = &cloud;
  m.box = box;
  m.radius2 = radius * radius;
  // The tree sees image points, whose offsets round differently from the minimum image; search (and make
  // images) slightly wider, then decide on the minimum-image vector exactly as the cell list does.
  const double reach = radius * (1.0 + 1e-12);
  m.reach2 = reach * reach;
  const Index n = cloud.size();
  m.pts.reserve(size_t(n));
  for (Index i = 0; i < n; ++i) {
    m.pts.push_back(cloud.x(i));
    m.owner.push_back(int(i));
  }
  // Periodic images: for each periodic direction, copy points (including earlier images) near a face.
  for (int k = 0; k < D; ++k) {
    if (!box.periodic[k]) continue;
    const double L = box.hi[k] - box.lo[k];
    const size_t cur = m.pts.size();
    for (size_t p = 0; p < cur; ++p) {
      const Vec<D> x = m.pts[p];
      if (x[k] < box.lo[k] + reach) { Vec<D> y = x; y[k] += L; m.pts.push_back(y); m.owner.push_back(m.owner[p]); }
      if (x[k] > box.hi[k] - reach) { Vec<D> y = x; y[k] -= L; m.pts.push_back(y); m.owner.push_back(m.owner[p]); }
    }
  }
  m.tree = std::make_unique<typename Impl::Tree>(D, m, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  m.tree->buildIndex();
}

template <int D> KdTreeSearch<D>::~KdTreeSearch() = default;

template <int D> void KdTreeSearch<D>::query(Index i, std::vector<PairCandidate<D>>& out) const {
  const auto& m = *impl_;
  const Vec<D> xi = m.cloud->x(i);
  std::vector<std::pair<size_t, double>> hits;
  nanoflann::SearchParams sp(32, 0.f, false);
  m.tree->radiusSearch(xi.data(), m.reach2, hits, sp);
  for (const auto& [p, d2] : hits) {
    const int j = m.owner[p];
    if (j == i) continue;
    // r_ij and the cut-off test exactly as in the cell list (bit-identical lists). Another image of the same
    // j is a multiple of a periodic length (> 2 radius) away from the minimum image: count it only once.
    const Vec<D> d = minimumImage<D>(xi, m.cloud->x(j), m.box);
    if (d.squaredNorm() >= m.radius2 || (m.pts[p] - xi - d).squaredNorm() > 0.25 * m.radius2) continue;
    out.push_back({j, d});
  }
}

template class KdTreeSearch<2>;
template class KdTreeSearch<3>;

} // namespace sph
