// Free-slip wall (see sph/boundary/FreeSlipWall.hpp).
#include "sph/boundary/FreeSlipWall.hpp"

namespace sph {

template <int D> void FreeSlipWall<D>::setUp(WallPoints<D>& w) const {
  w.velocity.assign(w.size(), Vec<D>::Zero());
  w.acceleration.assign(w.size(), Vec<D>::Zero());
}

template <int D>
void FreeSlipWall<D>::extendVelocity(const WallPoints<D>& w, const std::vector<Vec<D>>& mirrorVelocity,
                                     std::vector<Vec<D>>& out) const {
#pragma omp parallel for schedule(static)
  for (size_t k = 0; k < w.size(); ++k) {
    const Vec<D> n = (w.position[k] - w.boundaryPoint[k]).normalized();
    out[k] = mirrorVelocity[k] - 2.0 * mirrorVelocity[k].dot(n) * n;
  }
}

template class FreeSlipWall<2>;
template class FreeSlipWall<3>;

} // namespace sph
