// Verlet list (see sph/neighbours/VerletList.hpp).
#include "sph/neighbours/VerletList.hpp"

#include <algorithm>

namespace sph {

template <int D>
bool VerletList<D>::reusable(const ParticleCloud<D>& cloud, const Box<D>& box, const NeighbourSettings& s, double halfSkin) const {
  const Index n = cloud.size();
  if (!valid_ || searchedAt_.rows() != n || s.h != h_ || s.kernel != kernel_ || s.backend != backend_ || skinUsed_ <= 0) return false;
  const bool masked = s.rows != nullptr;
  if (masked != !candidates_.searchedRows.empty() || (masked && *s.rows != candidates_.searchedRows)) return false;
  const double limit2 = halfSkin * halfSkin;
  bool within = true;
#pragma omp parallel for schedule(static) reduction(&& : within)
  for (Index i = 0; i < n; ++i) {
    const Vec<D> x0 = searchedAt_.row(i).transpose();
    within = within && minimumImage<D>(x0, cloud.x(i), box).squaredNorm() < limit2;
  }
  return within;
}

template <int D>
NeighbourList<D> VerletList<D>::update(const ParticleCloud<D>& cloud, const Box<D>& box, const NeighbourSettings& s) {
  const double radius = kernelSupport(s.kernel) * s.h;
  double skin = skinOverH_ * s.h;
  for (int k = 0; k < D; ++k) // the skin a periodic length leaves room for (a margin of 1e-9 of the length)
    if (box.periodic[k]) skin = std::min(skin, 0.5 * (box.hi[k] - box.lo[k]) * (1 - 1e-9) - radius);
  if (!(skin > 0)) {
    valid_ = false;
    ++searches_;
    return buildNeighbourList<D>(cloud, box, s);
  }
  if (!reusable(cloud, box, s, 0.5 * skinUsed_)) {
    candidates_ = searchPairs<D>(cloud, box, radius + skin, s.backend, s.rows, candidates_.pairCount());
    searchedAt_ = cloud.position;
    h_ = s.h;
    kernel_ = s.kernel;
    backend_ = s.backend;
    skinUsed_ = skin;
    valid_ = true;
    ++searches_;
  } else {
    ++reuses_;
  }
  return filterNeighbourList<D>(candidates_, cloud, box, s);
}

template class VerletList<2>;
template class VerletList<3>;

} // namespace sph
