// Neighbour-list construction: search (either backend) then kernel evaluation, templated on the kernel.
//
// Particles are split into contiguous chunks, one per thread; each thread searches its chunk into a local
// buffer of neighbour indices (4 bytes per pair, not the 24 of a candidate: the buffers were the peak of an ISPH
// step), then rows are written into the CSR arrays with r_ij recomputed as the minimum image, which is how both
// backends compute it. Rows are sorted by j, so the list (and everything built on it) is identical for any
// thread count and either backend.
#include "sph/neighbours/NeighbourList.hpp"
#include "sph/neighbours/CellListSearch.hpp"
#include "sph/neighbours/KdTreeSearch.hpp"

#include <algorithm>
#include <omp.h>

namespace sph {

namespace {

template <int D, class Search, class K>
NeighbourList<D> build(const ParticleCloud<D>& cloud, const Box<D>& box, const Search& search, const NeighbourSettings& s) {
  const KernelEval<K, D> ker(s.h);
  const Index n = cloud.size();
  NeighbourList<D> nl;
  nl.h = s.h;
  nl.radius = ker.radius();
  nl.selfW = ker.W(0.0);
  nl.kernel = s.kernel;
  nl.offset.assign(size_t(n) + 1, 0);
  if (s.rows) {
    SPH_CHECK(Index(s.rows->size()) == n, "neighbour row mask has " << s.rows->size() << " entries for " << n << " particles");
    nl.searchedRows = *s.rows;
  }

  const int nt = std::max(1, omp_get_max_threads());
  std::vector<std::vector<int>> local(static_cast<size_t>(nt));
  std::vector<Index> chunkBegin(static_cast<size_t>(nt) + 1);
  for (int t = 0; t <= nt; ++t) chunkBegin[size_t(t)] = n * t / nt;
  // The buffers are allocated here, by the calling thread, for the expected pairs (the caller's figure, or one
  // estimated from 256 rows spread over the cloud) and 5 % more; a buffer grown inside the parallel region would
  // live in that thread's malloc arena, which keeps its pages apart from the rest of the heap.
  // Row i's neighbour indices appended to out (none for a row left out of the search); row: the backend's scratch.
  auto appendRow = [&](Index i, std::vector<int>& out, std::vector<PairCandidate<D>>& row) {
    if (!nl.searched(i)) return;
    if constexpr (requires { search.queryIndices(i, out); }) { // the indices straight into the buffer
      search.queryIndices(i, out);
    } else {
      row.clear();
      search.query(i, row);
      for (const auto& c : row) out.push_back(c.j);
    }
  };
  double expected = double(s.expectedPairs);
  if (expected <= 0 && n > 0) {
    const Index samples = std::min<Index>(n, 256);
    std::vector<int> probe;
    std::vector<PairCandidate<D>> probeRow;
    for (Index k = 0; k < samples; ++k) appendRow(k * n / samples, probe, probeRow);
    expected = double(probe.size()) / double(samples) * double(n);
  }
  for (int t = 0; t < nt; ++t) // the rows' share
    local[size_t(t)].reserve(size_t(expected * double(chunkBegin[size_t(t) + 1] - chunkBegin[size_t(t)]) /
                                    double(std::max<Index>(n, 1)) * 1.05) + 64);

#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num();
    // The buffer is the thread's own object until the end: with push_back into local[t] itself, the two
    // threads updated the end pointers of adjacent vector objects, one cache line, at every pair (false
    // sharing: this pass ran 1.3x faster on 2 threads than on 1, against 1.65x for the second pass).
    std::vector<int> buf = std::move(local[size_t(t)]); // empty, perhaps with the reserved capacity
    std::vector<PairCandidate<D>> row;
    for (Index i = chunkBegin[size_t(t)]; i < chunkBegin[size_t(t) + 1]; ++i) {
      const size_t first = buf.size();
      appendRow(i, buf, row);
      nl.offset[size_t(i) + 1] = Index(buf.size() - first);
      // Row sorted by j: insertion sort of the indices alone. The cloud is in cell order and the cells are
      // scanned in order, so a row comes out nearly sorted and this is close to one pass.
      for (size_t q = first + 1; q < buf.size(); ++q) {
        const int j = buf[q];
        size_t k = q;
        for (; k > first && buf[k - 1] > j; --k) buf[k] = buf[k - 1];
        buf[k] = j;
      }
    }
    local[size_t(t)] = std::move(buf);
  }
  for (Index i = 0; i < n; ++i) nl.offset[size_t(i) + 1] += nl.offset[size_t(i)];
  const Index np = nl.offset.back();
  nl.neighbour.resize(size_t(np));
  nl.rij.resize(D, np);
  nl.w.resize(np);
  nl.gradWFactor.resize(np);

#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num();
    const int* js = local[size_t(t)].data() - nl.offset[size_t(chunkBegin[size_t(t)])]; // indexed by pair
    for (Index i = chunkBegin[size_t(t)]; i < chunkBegin[size_t(t) + 1]; ++i) {
      const Vec<D> xi = cloud.x(i);
      for (Index p = nl.offset[size_t(i)]; p < nl.offset[size_t(i) + 1]; ++p) {
        const int j = js[p];
        const Vec<D> rij = minimumImage<D>(xi, cloud.x(j), box);
        const double r = rij.norm();
        nl.neighbour[size_t(p)] = j;
        nl.rij.col(p) = rij;
        nl.w[p] = ker.W(r);
        nl.gradWFactor[p] = r > 0 ? -ker.dWdr(r) / r : 0.0;
      }
    }
    std::vector<int>().swap(local[size_t(t)]);
  }
  return nl;
}

} // namespace

template <int D>
NeighbourList<D> buildNeighbourList(const ParticleCloud<D>& cloud, const Box<D>& box, const NeighbourSettings& s) {
  if (!(s.h > 0)) throw UserError("smoothing length must be positive");
  const double radius = kernelSupport(s.kernel) * s.h;
  for (int k = 0; k < D; ++k)
    if (box.periodic[k] && !(box.hi[k] - box.lo[k] > 2 * radius))
      throw UserError("periodic length in direction " + std::to_string(k) + " must exceed twice the support radius " +
                      std::to_string(radius));
  return withKernel(s.kernel, [&](auto kernelTag) {
    using K = decltype(kernelTag);
    if (s.backend == NeighbourBackend::KdTree) {
      KdTreeSearch<D> search(cloud, box, radius);
      return build<D, KdTreeSearch<D>, K>(cloud, box, search, s);
    }
    CellListSearch<D> search(cloud, box, radius);
    return build<D, CellListSearch<D>, K>(cloud, box, search, s);
  });
}

template NeighbourList<2> buildNeighbourList<2>(const ParticleCloud<2>&, const Box<2>&, const NeighbourSettings&);
template NeighbourList<3> buildNeighbourList<3>(const ParticleCloud<3>&, const Box<3>&, const NeighbourSettings&);

} // namespace sph
