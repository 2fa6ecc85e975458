// NoSlipWall<D>: a wall the fluid sticks to, fixed, translating with `value`, or rotating with `angularVelocity`
// about `centre` (or both).
//
//   U(b) = value + omega x (b - centre),   a(b) = omega x (omega x (b - centre))
//   u_w  = 2 U(b) - u_m
// so the velocity extended into the wall is antisymmetric about the surface and takes the wall's velocity on it
// (Morris et al. 1997; Marrone et al. 2011 for the mirror form). In 2D omega is a scalar (about z).
#include "sph/boundary/BoundaryConditionTable.hpp"

namespace sph {

template <int D> class NoSlipWall : public BoundaryCondition<D> {
public:
  static std::vector<BoundaryParameter> parameters() {
    return {{"value", 0, "wall velocity (default 0: a fixed wall; a lid's velocity)"},
            {"angularVelocity", -1, "angular velocity of a rotating wall (2D: about z; 3D: a vector)"},
            {"centre", 0, "centre of the rotation"}};
  }
  explicit NoSlipWall(const BoundaryValues& v);
  void setUp(WallPoints<D>& w) const override;
  void extendVelocity(const WallPoints<D>& w, const std::vector<Vec<D>>& mirrorVelocity,
                      std::vector<Vec<D>>& out) const override;

private:
  Vec<D> velocity_ = Vec<D>::Zero(), centre_ = Vec<D>::Zero();
  Eigen::Vector3d omega_ = Eigen::Vector3d::Zero();
  bool rotating_ = false;
};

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

SPH_BOUNDARY_CONDITION(NoSlipWall, "wall", "no-slip wall: fixed, moving with `value`, or rotating with `angularVelocity` about `centre`");
SPH_BOUNDARY_CONDITION(NoSlipWall, "lid", "no-slip wall moving with `value` (the model of wall, under the name the cavity cases use)");

} // namespace sph
