// Distance to a cloud's edge (see sph/verify/CloudEdge.hpp).
#include "sph/verify/CloudEdge.hpp"
#include "sph/operators/SupportShape.hpp"

#include <limits>
#include <nanoflann.hpp>

namespace sph {

namespace {
template <int D> struct EdgePoints {
  std::vector<Vec<D>> pts;
  size_t kdtree_get_point_count() const { return pts.size(); }
  double kdtree_get_pt(size_t i, size_t k) const { return pts[i][int(k)]; }
  template <class B> bool kdtree_get_bbox(B&) const { return false; }
};
} // namespace

template <int D> std::vector<double> edgeDistances(const ParticleCloud<D>& cloud, const NeighbourList<D>& nl) {
  const Index n = cloud.size();
  EdgePoints<D> edge;
  std::vector<char> onEdge(size_t(n), 0);
  for (Index i = 0; i < n; ++i)
    if (supportFullness<D>(i, cloud, nl) < kEdgeFullness) {
      onEdge[size_t(i)] = 1;
      edge.pts.push_back(cloud.x(i));
    }
  std::vector<double> d(size_t(n), std::numeric_limits<double>::infinity());
  if (edge.pts.empty()) return d;
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, EdgePoints<D>>, EdgePoints<D>, D, size_t>;
  Tree tree(D, edge, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    if (onEdge[size_t(i)]) {
      d[size_t(i)] = 0;
      continue;
    }
    const Vec<D> x = cloud.x(i);
    size_t nearest = 0;
    double d2 = 0;
    nanoflann::KNNResultSet<double, size_t> result(1);
    result.init(&nearest, &d2);
    tree.findNeighbors(result, x.data(), nanoflann::SearchParams());
    d[size_t(i)] = std::sqrt(d2);
  }
  return d;
}

template std::vector<double> edgeDistances<2>(const ParticleCloud<2>&, const NeighbourList<2>&);
template std::vector<double> edgeDistances<3>(const ParticleCloud<3>&, const NeighbourList<3>&);

} // namespace sph
