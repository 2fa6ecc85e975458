// No-slip wall (see sph/boundary/NoSlipWall.hpp).
#include "sph/boundary/NoSlipWall.hpp"

namespace sph {

namespace {
template <int D> Vec<D> take(const BoundaryValues& v, const char* name) {
  Vec<D> out = Vec<D>::Zero();
  if (auto it = v.find(name); it != v.end())
    for (int d = 0; d < D && size_t(d) < it->second.size(); ++d) out[d] = it->second[size_t(d)];
  return out;
}
template <int D> Eigen::Vector3d lift(const Vec<D>& r) {
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  out.head<D>() = r;
  return out;
}
} // namespace

template <int D> NoSlipWall<D>::NoSlipWall(const BoundaryValues& v) : velocity_(take<D>(v, "value")), centre_(take<D>(v, "centre")) {
  if (auto it = v.find("angularVelocity"); it != v.end()) {
    if constexpr (D == 2) {
      if (!it->second.empty()) omega_[2] = it->second[0];
    } else {
      for (int d = 0; d < 3 && size_t(d) < it->second.size(); ++d) omega_[d] = it->second[size_t(d)];
    }
  }
  rotating_ = omega_.squaredNorm() > 0;
}

template <int D> void NoSlipWall<D>::setUp(WallPoints<D>& w) const {
  w.velocity.assign(w.size(), velocity_);
  w.acceleration.assign(w.size(), Vec<D>::Zero());
  if (!rotating_) return;
  for (size_t k = 0; k < w.size(); ++k) {
    const Eigen::Vector3d r = lift<D>(Vec<D>(w.boundaryPoint[k] - centre_));
    const Eigen::Vector3d u = omega_.cross(r);
    w.velocity[k] += u.head<D>();
    w.acceleration[k] = omega_.cross(u).head<D>();
  }
}

template <int D>
void NoSlipWall<D>::extendVelocity(const WallPoints<D>& w, const std::vector<Vec<D>>& mirrorVelocity,
                                   std::vector<Vec<D>>& out) const {
#pragma omp parallel for schedule(static)
  for (size_t k = 0; k < w.size(); ++k) out[k] = 2.0 * w.velocity[k] - mirrorVelocity[k];
}

template class NoSlipWall<2>;
template class NoSlipWall<3>;

} // namespace sph
