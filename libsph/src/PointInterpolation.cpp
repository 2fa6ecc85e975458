// Moving-least-squares point interpolation (see sph/operators/PointInterpolation.hpp).
#include "sph/operators/PointInterpolation.hpp"
#include "sph/core/ReciprocalCondition.hpp"
#include "sph/neighbours/CellListSearch.hpp"

#include <Eigen/LU>

#include <algorithm>

namespace sph {

template <int D>
PointInterpolation<D> buildPointInterpolation(const ParticleCloud<D>& cloud, const Box<D>& box,
                                              const std::vector<char>& isSource, const std::vector<Vec<D>>& points,
                                              KernelType kernel, double h) {
  if (points.empty()) return {}; // no cell list over the cloud for nothing (a periodic box has no wall points)
  return withKernel(kernel, [&](auto tag) {
    using K = decltype(tag);
    const KernelEval<K, D> ker(h);
    CellListSearch<D> search(cloud, box, ker.radius());
    // One row per point, built in parallel into per-point lists, then concatenated in point order (the same
    // result for any thread count).
    struct Row {
      std::vector<std::pair<int, double>> entries; // (source, weight)
      bool empty = false, shepard = false;
    };
    std::vector<Row> rows(points.size());
    using P = Eigen::Matrix<double, D + 1, 1>;
#pragma omp parallel
    {
      std::vector<PairCandidate<D>> cand;
      std::vector<P> basis;
#pragma omp for schedule(static)
      for (size_t r = 0; r < points.size(); ++r) {
        Row& row = rows[r];
        cand.clear();
        basis.clear();
        search.queryPoint(points[r], cand);
        // by source index: the weights' bits do not depend on the order the search visits its cells in
        std::sort(cand.begin(), cand.end(), [](const auto& a, const auto& b) { return a.j < b.j; });
        Eigen::Matrix<double, D + 1, D + 1> M = Eigen::Matrix<double, D + 1, D + 1>::Zero();
        double sum = 0;
        for (const auto& c : cand) {
          if (!isSource[size_t(c.j)]) continue;
          const double vw = cloud.volume[c.j] * ker.W(c.rij.norm());
          if (vw <= 0) continue;
          P pk;
          pk << 1.0, c.rij / h;
          M.noalias() += vw * pk * pk.transpose();
          row.entries.emplace_back(c.j, vw);
          basis.push_back(pk);
          sum += vw;
        }
        if (row.entries.empty()) {
          row.empty = true;
          continue;
        }
        Eigen::PartialPivLU<Eigen::Matrix<double, D + 1, D + 1>> lu(M);
        const bool mls = reciprocalCondition(M, smallInverse(M)) > 1e-8;
        P a = P::Zero();
        if (mls) a = lu.solve(P::Unit(0));
        row.shepard = !mls;
        for (size_t k = 0; k < row.entries.size(); ++k)
          row.entries[k].second = mls ? row.entries[k].second * basis[k].dot(a) : row.entries[k].second / sum;
      }
    }
    PointInterpolation<D> pi;
    pi.offset.reserve(points.size() + 1);
    for (const Row& row : rows) {
      pi.emptyRows += row.empty;
      pi.shepardFallbacks += row.shepard;
      for (const auto& [j, w] : row.entries) {
        pi.source.push_back(j);
        pi.weight.push_back(w);
      }
      pi.offset.push_back(Index(pi.source.size()));
    }
    return pi;
  });
}

template PointInterpolation<2> buildPointInterpolation<2>(const ParticleCloud<2>&, const Box<2>&, const std::vector<char>&,
                                                          const std::vector<Vec<2>>&, KernelType, double);
template PointInterpolation<3> buildPointInterpolation<3>(const ParticleCloud<3>&, const Box<3>&, const std::vector<char>&,
                                                          const std::vector<Vec<3>>&, KernelType, double);

} // namespace sph
