// Halo<D> (see sph/parallel/Halo.hpp).
#include "sph/parallel/Halo.hpp"
#include "sph/parallel/CloudTransfer.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace sph {

namespace {
// Distance from x to the box [lo, hi], each periodic component taken to its nearest image.
template <int D> double distanceToBox(const Vec<D>& x, const Vec<D>& lo, const Vec<D>& hi, const Box<D>& domain) {
  double d2 = 0;
  for (int d = 0; d < D; ++d) {
    auto gap = [&](double v) { return std::max({lo[d] - v, 0.0, v - hi[d]}); };
    double g = gap(x[d]);
    if (domain.periodic[size_t(d)]) {
      const double L = domain.hi[d] - domain.lo[d];
      g = std::min({g, gap(x[d] - L), gap(x[d] + L)});
    }
    d2 += g * g;
  }
  return std::sqrt(d2);
}

// The shortest interval [lo, hi] (hi - lo <= L, hi possibly beyond domain.hi) that holds every coordinate of
// `values` up to a multiple of L = hi - lo of the periodic direction d: a rank whose particles crossed a periodic
// face keeps a box as tight as before (their plain extremes would span the whole direction). The largest circular
// run of empty bins of width `bin` is left out, then the extremes are exact.
template <int D> std::pair<double, double> periodicExtent(const Eigen::Ref<const Eigen::VectorXd>& values, const Box<D>& domain,
                                                         int d, double bin) {
  const double L = domain.hi[d] - domain.lo[d];
  const Index bins = std::max<Index>(1, Index(std::floor(L / bin)));
  std::vector<char> used(static_cast<size_t>(bins), 0);
  auto binOf = [&](double v) {
    const double u = std::fmod(v - domain.lo[d], L);
    return std::clamp(Index((u < 0 ? u + L : u) / L * double(bins)), Index(0), bins - 1);
  };
  for (Index i = 0; i < values.size(); ++i) used[size_t(binOf(values[i]))] = 1;
  // the longest circular run of empty bins: the arc starts at the first bin after it
  Index bestRun = 0, bestEnd = 0, run = 0;
  for (Index k = 0; k < 2 * bins; ++k) {
    run = used[size_t(k % bins)] ? 0 : std::min(run + 1, bins);
    if (run > bestRun) bestRun = run, bestEnd = k % bins;
  }
  if (bestRun == 0 || bestRun == bins) return {values.minCoeff(), values.maxCoeff()};
  const double start = domain.lo[d] + double((bestEnd + 1) % bins) * (L / double(bins));
  double lo = 1e300, hi = -1e300;
  for (Index i = 0; i < values.size(); ++i) {
    double u = std::fmod(values[i] - start, L);
    if (u < 0) u += L;
    lo = std::min(lo, start + u), hi = std::max(hi, start + u);
  }
  return {lo, hi};
}
} // namespace

template <int D>
Halo<D>::Halo(const Communicator& comm, const ParticleCloud<D>& own, const Box<D>& domain, double depth, ParticleCloud<D>& local)
    : comm_(comm), owned_(own.size()) {
  const int P = comm.size();
  // every rank's box around its own particles (an empty rank: an inverted box, which nothing is near)
  std::vector<double> boxes(static_cast<size_t>(P) * 2 * D);
  {
    std::vector<double> mine(2 * D);
    for (int d = 0; d < D; ++d) {
      mine[size_t(d)] = own.size() ? own.position.col(d).minCoeff() : 1e300;
      mine[size_t(D + d)] = own.size() ? own.position.col(d).maxCoeff() : -1e300;
      if (own.size() && domain.periodic[size_t(d)])
        std::tie(mine[size_t(d)], mine[size_t(D + d)]) = periodicExtent<D>(own.position.col(d), domain, d, depth / 4);
    }
    if (comm.distributed()) MPI_Allgather(mine.data(), 2 * D, MPI_DOUBLE, boxes.data(), 2 * D, MPI_DOUBLE, comm.comm());
    else boxes = mine;
  }
  send_.assign(size_t(P), {});
  for (int q = 0; q < P; ++q) {
    if (q == comm.rank()) continue;
    Vec<D> lo, hi;
    for (int d = 0; d < D; ++d) lo[d] = boxes[size_t(q) * 2 * D + size_t(d)], hi[d] = boxes[size_t(q) * 2 * D + size_t(D + d)];
    if (!(lo[0] <= hi[0])) continue;
    for (Index i = 0; i < own.size(); ++i)
      if (distanceToBox<D>(own.x(i), lo, hi, domain) <= depth) send_[size_t(q)].push_back(i);
  }
  ParticleCloud<D> copies = exchangeParticles(comm, own, send_, &received_);
  count(D + 2 + int(own.scalars.size()) + D * int(own.vectors.size())); // (a particle's row, CloudTransfer.hpp)
  copies_ = copies.size();
  local = own;
  local.append(copies);
}

template <int D> void Halo<D>::exchangeColumns(double* data, Index rows, int columns, const std::vector<Index>& where) const {
  const int P = comm_.size();
  SPH_CHECK(rows == owned_ + copies_, "halo exchange of a field of " << rows << " rows on " << owned_ + copies_ << " particles");
  if (!comm_.distributed()) return; // (one rank has no copies)
  auto row = [&](Index i) { return where.empty() ? i : where[size_t(i)]; };
  std::vector<int> sendCount(static_cast<size_t>(P)), sendDispl(static_cast<size_t>(P)), recvCount(static_cast<size_t>(P)), recvDispl(static_cast<size_t>(P));
  std::vector<double> out, in(static_cast<size_t>(copies_) * size_t(columns));
  for (int q = 0, at = 0, from = 0; q < P; ++q) {
    sendCount[size_t(q)] = int(send_[size_t(q)].size()) * columns;
    sendDispl[size_t(q)] = at;
    at += sendCount[size_t(q)];
    for (Index i : send_[size_t(q)])
      for (int c = 0; c < columns; ++c) out.push_back(data[size_t(c) * size_t(rows) + size_t(row(i))]);
    recvCount[size_t(q)] = int(received_[size_t(q)]) * columns;
    recvDispl[size_t(q)] = from;
    from += recvCount[size_t(q)];
  }
  count(columns);
  MPI_Alltoallv(out.data(), sendCount.data(), sendDispl.data(), MPI_DOUBLE, in.data(), recvCount.data(), recvDispl.data(),
                MPI_DOUBLE, comm_.comm());
  for (Index k = 0; k < copies_; ++k)
    for (int c = 0; c < columns; ++c) data[size_t(c) * size_t(rows) + size_t(row(owned_ + k))] = in[size_t(k) * size_t(columns) + size_t(c)];
}

template <int D> void Halo<D>::exchange(Eigen::VectorXd& f, const std::vector<Index>& where) const {
  exchangeColumns(f.data(), f.size(), 1, where);
}
template <int D> void Halo<D>::exchange(typename ParticleCloud<D>::VectorField& f, const std::vector<Index>& where) const {
  exchangeColumns(f.data(), f.rows(), D, where); // column-major: column c starts at c * rows
}

template <int D> void Halo<D>::count(int columns) const {
  for (const auto& list : send_)
    if (!list.empty()) bytesSent_ += (long long)list.size() * columns * (long long)sizeof(double), ++messagesSent_;
}

template class Halo<2>;
template class Halo<3>;

} // namespace sph
