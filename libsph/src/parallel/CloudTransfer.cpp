// Particles between ranks (see sph/parallel/CloudTransfer.hpp).
#include "sph/parallel/CloudTransfer.hpp"

#include <numeric>

namespace sph {

namespace {
template <int D> int rowWidth(const ParticleCloud<D>& c) { return D + 2 + int(c.scalars.size()) + D * int(c.vectors.size()); }

template <int D> void packRow(const ParticleCloud<D>& c, Index i, double* out) {
  for (int d = 0; d < D; ++d) *out++ = c.position(i, d);
  *out++ = c.volume[i];
  *out++ = double(c.marker[size_t(i)]);
  for (const auto& [name, f] : c.scalars) *out++ = f[i];
  for (const auto& [name, f] : c.vectors)
    for (int d = 0; d < D; ++d) *out++ = f(i, d);
}

// A cloud of n rows with the fields of `like`, filled from packed rows.
template <int D> ParticleCloud<D> unpackRows(const ParticleCloud<D>& like, const std::vector<double>& buffer, Index n) {
  ParticleCloud<D> c(n);
  for (const auto& [name, f] : like.scalars) c.scalar(name);
  for (const auto& [name, f] : like.vectors) c.vector(name);
  const int w = rowWidth(like);
  for (Index i = 0; i < n; ++i) {
    const double* in = buffer.data() + size_t(i) * size_t(w);
    for (int d = 0; d < D; ++d) c.position(i, d) = *in++;
    c.volume[i] = *in++;
    c.marker[size_t(i)] = int(*in++);
    for (auto& [name, f] : c.scalars) f[i] = *in++;
    for (auto& [name, f] : c.vectors)
      for (int d = 0; d < D; ++d) f(i, d) = *in++;
  }
  return c;
}
} // namespace

template <int D>
ParticleCloud<D> exchangeParticles(const Communicator& comm, const ParticleCloud<D>& cloud,
                                   const std::vector<std::vector<Index>>& rows, std::vector<Index>* received) {
  const int P = comm.size(), w = rowWidth(cloud);
  SPH_CHECK(int(rows.size()) == P, "exchangeParticles: " << rows.size() << " send lists for " << P << " ranks");
  std::vector<int> sendCount(static_cast<size_t>(P)), recvCount(static_cast<size_t>(P)), sendDispl(static_cast<size_t>(P)), recvDispl(static_cast<size_t>(P));
  size_t total = 0;
  for (int q = 0; q < P; ++q) total += rows[size_t(q)].size();
  std::vector<double> out(total * size_t(w));
  size_t at = 0;
  for (int q = 0; q < P; ++q) {
    sendCount[size_t(q)] = int(rows[size_t(q)].size()) * w;
    sendDispl[size_t(q)] = int(at * size_t(w));
    for (Index i : rows[size_t(q)]) packRow(cloud, i, out.data() + (at++) * size_t(w));
  }
  if (comm.distributed()) MPI_Alltoall(sendCount.data(), 1, MPI_INT, recvCount.data(), 1, MPI_INT, comm.comm());
  else recvCount = sendCount;
  long long in = 0;
  for (int q = 0; q < P; ++q) {
    SPH_CHECK(recvCount[size_t(q)] % w == 0, "rank " << q << " sent particles of another field layout");
    recvDispl[size_t(q)] = int(in);
    in += recvCount[size_t(q)];
  }
  std::vector<double> buffer(static_cast<size_t>(in));
  if (comm.distributed())
    MPI_Alltoallv(out.data(), sendCount.data(), sendDispl.data(), MPI_DOUBLE, buffer.data(), recvCount.data(),
                  recvDispl.data(), MPI_DOUBLE, comm.comm());
  else
    buffer = out;
  if (received) {
    received->resize(static_cast<size_t>(P));
    for (int q = 0; q < P; ++q) (*received)[size_t(q)] = recvCount[size_t(q)] / w;
  }
  return unpackRows(cloud, buffer, Index(in / w));
}

template <int D> ParticleCloud<D> gatherParticles(const Communicator& comm, const ParticleCloud<D>& cloud) {
  std::vector<std::vector<Index>> rows(size_t(comm.size()));
  rows[0].resize(size_t(cloud.size()));
  std::iota(rows[0].begin(), rows[0].end(), Index(0));
  return exchangeParticles(comm, cloud, rows);
}

template <int D> ParticleCloud<D> selectParticles(const ParticleCloud<D>& cloud, const std::vector<Index>& keep) {
  const Index n = Index(keep.size());
  ParticleCloud<D> c(n);
  for (Index k = 0; k < n; ++k) {
    const Index i = keep[size_t(k)];
    c.position.row(k) = cloud.position.row(i);
    c.volume[k] = cloud.volume[i];
    c.marker[size_t(k)] = cloud.marker[size_t(i)];
  }
  for (const auto& [name, f] : cloud.scalars) {
    auto& g = c.scalar(name);
    for (Index k = 0; k < n; ++k) g[k] = f[keep[size_t(k)]];
  }
  for (const auto& [name, f] : cloud.vectors) {
    auto& g = c.vector(name);
    for (Index k = 0; k < n; ++k) g.row(k) = f.row(keep[size_t(k)]);
  }
  return c;
}

#define SPH_INSTANTIATE(D)                                                                                           \
  template ParticleCloud<D> exchangeParticles<D>(const Communicator&, const ParticleCloud<D>&,                      \
                                                 const std::vector<std::vector<Index>>&, std::vector<Index>*);       \
  template ParticleCloud<D> gatherParticles<D>(const Communicator&, const ParticleCloud<D>&);                        \
  template ParticleCloud<D> selectParticles<D>(const ParticleCloud<D>&, const std::vector<Index>&);
SPH_INSTANTIATE(2)
SPH_INSTANTIATE(3)
#undef SPH_INSTANTIATE

} // namespace sph
