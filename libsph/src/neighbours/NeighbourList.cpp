// Neighbour-list construction: search (either backend) then kernel evaluation, templated on the kernel; or the
// kernel evaluation of the candidates a wider search kept (filterNeighbourList, for a Verlet list).
//
// Particles are split into contiguous chunks, one per thread; each thread searches its chunk into a local
// buffer of neighbour indices (4 bytes per pair, not the 24 of a candidate: the buffers were the peak of an ISPH
// step), then the pairs are written with r_ij recomputed as the minimum image, which is how both backends
// compute it. Rows are sorted by j, so the list (and everything built on it) is identical for any thread count,
// either backend and from either path.
#include "sph/neighbours/NeighbourList.hpp"
#include "sph/neighbours/CellListSearch.hpp"
#include "sph/neighbours/KdTreeSearch.hpp"

#include <algorithm>
#include <omp.h>

namespace sph {

namespace {

// The kernel values of pairs [begin, end) whose r_ij is written and whose gradWFactor holds |r_ij|^2 for now: |r_ij|,
// w_ij and the grad-w factor -W'(r)/r. A loop of its own, without branches or calls, that the compiler vectorises
// (with r_ij in the same pass per pair, the square root's latency was the loop's). The same bits as pair by pair:
// every operation is the same, in the same order. Every pair is within the support (|r_ij| < radius, as the search
// tested), so the kernel's branch beyond it is not taken.
template <int D, class K> inline void writeKernelValues(NeighbourList<D>& nl, Index begin, Index end, const KernelEval<K, D>& ker) {
  double* w = nl.w.data();
  double* factor = nl.gradWFactor.data();
  for (Index p = begin; p < end; ++p) {
    const double r = std::sqrt(factor[p]);
    w[p] = ker.W(r);
    factor[p] = r > 0 ? -ker.dWdr(r) / r : 0.0;
  }
}

// Pair p's r_ij (the minimum image, as both backends compute it), and |r_ij|^2 in gradWFactor for writeKernelValues.
template <int D> inline void writeSeparation(NeighbourList<D>& nl, Index p, const Vec<D>& rij) {
  for (int k = 0; k < D; ++k) nl.rij.data()[D * p + k] = rij[k];
  nl.gradWFactor.data()[p] = rij.squaredNorm();
}

template <int D> void checkPeriodicLength(const Box<D>& box, double radius) {
  for (int k = 0; k < D; ++k)
    if (box.periodic[k] && !(box.hi[k] - box.lo[k] > 2 * radius))
      throw UserError("periodic length in direction " + std::to_string(k) + " must exceed twice the support radius " +
                      std::to_string(radius));
}

template <int D, class Search>
PairPattern search(const ParticleCloud<D>& cloud, const Search& search, const std::vector<char>* rows, Index expectedPairs) {
  const Index n = cloud.size();
  PairPattern pat;
  pat.offset.assign(size_t(n) + 1, 0);
  if (rows) {
    SPH_CHECK(Index(rows->size()) == n, "neighbour row mask has " << rows->size() << " entries for " << n << " particles");
    pat.searchedRows = *rows;
  }
  auto searched = [&](Index i) { return pat.searchedRows.empty() || pat.searchedRows[size_t(i)] != 0; };

  const int nt = std::max(1, omp_get_max_threads());
  std::vector<std::vector<int>> local(static_cast<size_t>(nt));
  std::vector<Index> chunkBegin(static_cast<size_t>(nt) + 1);
  for (int t = 0; t <= nt; ++t) chunkBegin[size_t(t)] = n * t / nt;
  // The buffers are allocated here, by the calling thread, for the expected pairs (the caller's figure, or one
  // estimated from 256 rows spread over the cloud) and 5 % more; a buffer grown inside the parallel region would
  // live in that thread's malloc arena, which keeps its pages apart from the rest of the heap.
  // Row i's neighbour indices appended to out (none for a row left out of the search); row: the backend's scratch.
  auto appendRow = [&](Index i, std::vector<int>& out, std::vector<PairCandidate<D>>& row) {
    if (!searched(i)) return;
    if constexpr (requires { search.queryIndices(i, out); }) { // the indices straight into the buffer
      search.queryIndices(i, out);
    } else {
      row.clear();
      search.query(i, row);
      for (const auto& c : row) out.push_back(c.j);
    }
  };
  double expected = double(expectedPairs);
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
      pat.offset[size_t(i) + 1] = Index(buf.size() - first);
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
  for (Index i = 0; i < n; ++i) pat.offset[size_t(i) + 1] += pat.offset[size_t(i)];
  pat.neighbour.resize(size_t(pat.offset.back()));
#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num();
    std::copy(local[size_t(t)].begin(), local[size_t(t)].end(), pat.neighbour.begin() + pat.offset[size_t(chunkBegin[size_t(t)])]);
    std::vector<int>().swap(local[size_t(t)]);
  }
  return pat;
}

// The list's header (kernel, h, radius, W(0)) and pattern, with room for the pair geometry.
template <int D, class K> NeighbourList<D> emptyList(const KernelEval<K, D>& ker, const NeighbourSettings& s, Index n) {
  NeighbourList<D> nl;
  nl.h = s.h;
  nl.radius = ker.radius();
  nl.selfW = ker.W(0.0);
  nl.kernel = s.kernel;
  nl.offset.assign(size_t(n) + 1, 0);
  return nl;
}

template <int D> void allocateGeometry(NeighbourList<D>& nl) {
  const Index np = nl.offset.back();
  nl.rij.resize(D, np);
  nl.w.resize(np);
  nl.gradWFactor.resize(np);
}

template <int D, class K> NeighbourList<D> fromPattern(PairPattern pat, const ParticleCloud<D>& cloud, const Box<D>& box, const NeighbourSettings& s) {
  const KernelEval<K, D> ker(s.h);
  const Index n = cloud.size();
  NeighbourList<D> nl = emptyList<D, K>(ker, s, n);
  nl.offset = std::move(pat.offset);
  nl.neighbour = std::move(pat.neighbour);
  nl.searchedRows = std::move(pat.searchedRows);
  allocateGeometry(nl);
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    const Vec<D> xi = cloud.x(i);
    const Index b = nl.offset[size_t(i)], e = nl.offset[size_t(i) + 1];
    for (Index p = b; p < e; ++p) writeSeparation<D>(nl, p, minimumImage<D>(xi, cloud.x(nl.neighbour[size_t(p)]), box));
    writeKernelValues<D, K>(nl, b, e, ker);
  }
  return nl;
}

template <int D, class K>
NeighbourList<D> filter(const PairPattern& candidates, const ParticleCloud<D>& cloud, const Box<D>& box, const NeighbourSettings& s) {
  const KernelEval<K, D> ker(s.h);
  const Index n = cloud.size();
  const double radius2 = ker.radius() * ker.radius();
  NeighbourList<D> nl = emptyList<D, K>(ker, s, n);
  nl.searchedRows = candidates.searchedRows;
  // two passes over the candidates: the rows' sizes, then the pairs (the same test, |r_ij|^2 < radius^2, on the
  // same minimum-image vector as the search, so the kept pairs are those a search would find)
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    const Vec<D> xi = cloud.x(i);
    Index kept = 0;
    for (Index p = candidates.offset[size_t(i)]; p < candidates.offset[size_t(i) + 1]; ++p)
      kept += minimumImage<D>(xi, cloud.x(candidates.neighbour[size_t(p)]), box).squaredNorm() < radius2;
    nl.offset[size_t(i) + 1] = kept;
  }
  for (Index i = 0; i < n; ++i) nl.offset[size_t(i) + 1] += nl.offset[size_t(i)];
  nl.neighbour.resize(size_t(nl.offset.back()));
  allocateGeometry(nl);
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    const Vec<D> xi = cloud.x(i);
    Index q = nl.offset[size_t(i)];
    for (Index p = candidates.offset[size_t(i)]; p < candidates.offset[size_t(i) + 1]; ++p) {
      const int j = candidates.neighbour[size_t(p)];
      const Vec<D> rij = minimumImage<D>(xi, cloud.x(j), box);
      if (!(rij.squaredNorm() < radius2)) continue;
      nl.neighbour[size_t(q)] = j;
      writeSeparation<D>(nl, q++, rij);
    }
    writeKernelValues<D, K>(nl, nl.offset[size_t(i)], q, ker);
  }
  return nl;
}

} // namespace

template <int D>
PairPattern searchPairs(const ParticleCloud<D>& cloud, const Box<D>& box, double radius, NeighbourBackend backend,
                        const std::vector<char>* rows, Index expectedPairs) {
  if (!(radius > 0)) throw UserError("search radius must be positive");
  checkPeriodicLength(box, radius);
  if (backend == NeighbourBackend::KdTree) return search<D>(cloud, KdTreeSearch<D>(cloud, box, radius), rows, expectedPairs);
  return search<D>(cloud, CellListSearch<D>(cloud, box, radius), rows, expectedPairs);
}

template <int D>
NeighbourList<D> buildNeighbourList(const ParticleCloud<D>& cloud, const Box<D>& box, const NeighbourSettings& s) {
  if (!(s.h > 0)) throw UserError("smoothing length must be positive");
  PairPattern pat = searchPairs<D>(cloud, box, kernelSupport(s.kernel) * s.h, s.backend, s.rows, s.expectedPairs);
  return withKernel(s.kernel, [&](auto kernelTag) { return fromPattern<D, decltype(kernelTag)>(std::move(pat), cloud, box, s); });
}

template <int D>
NeighbourList<D> filterNeighbourList(const PairPattern& candidates, const ParticleCloud<D>& cloud, const Box<D>& box,
                                     const NeighbourSettings& s) {
  if (!(s.h > 0)) throw UserError("smoothing length must be positive");
  SPH_CHECK(Index(candidates.offset.size()) == cloud.size() + 1, "candidate pattern of " << candidates.offset.size() - 1
                                                                 << " rows for " << cloud.size() << " particles");
  return withKernel(s.kernel, [&](auto kernelTag) { return filter<D, decltype(kernelTag)>(candidates, cloud, box, s); });
}

template <int D> void NeighbourList<D>::dropNeighbours(const std::vector<char>& drop) {
  Index out = 0;
  for (Index i = 0; i < size(); ++i) {
    const Index from = offset[size_t(i)], to = offset[size_t(i) + 1];
    offset[size_t(i)] = out;
    for (Index q = from; q < to; ++q) {
      if (drop[size_t(neighbour[size_t(q)])]) continue;
      neighbour[size_t(out)] = neighbour[size_t(q)];
      rij.col(out) = rij.col(q);
      w[out] = w[q];
      gradWFactor[out] = gradWFactor[q];
      ++out;
    }
  }
  offset.back() = out;
  neighbour.resize(size_t(out));
  rij.conservativeResize(D, out);
  w.conservativeResize(out);
  gradWFactor.conservativeResize(out);
}
template void NeighbourList<2>::dropNeighbours(const std::vector<char>&);
template void NeighbourList<3>::dropNeighbours(const std::vector<char>&);

template NeighbourList<2> buildNeighbourList<2>(const ParticleCloud<2>&, const Box<2>&, const NeighbourSettings&);
template NeighbourList<3> buildNeighbourList<3>(const ParticleCloud<3>&, const Box<3>&, const NeighbourSettings&);
template PairPattern searchPairs<2>(const ParticleCloud<2>&, const Box<2>&, double, NeighbourBackend, const std::vector<char>*, Index);
template PairPattern searchPairs<3>(const ParticleCloud<3>&, const Box<3>&, double, NeighbourBackend, const std::vector<char>*, Index);
template NeighbourList<2> filterNeighbourList<2>(const PairPattern&, const ParticleCloud<2>&, const Box<2>&, const NeighbourSettings&);
template NeighbourList<3> filterNeighbourList<3>(const PairPattern&, const ParticleCloud<3>&, const Box<3>&, const NeighbourSettings&);

} // namespace sph
