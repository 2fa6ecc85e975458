// NoSlipWall<D>: a wall the fluid sticks to, fixed, translating with `value`, or rotating with `angularVelocity`
// about `centre` (or both).
//
//   U(b) = value + omega x (b - centre),   a(b) = omega x (omega x (b - centre))
//   u_w  = 2 U(b) - u_m
// so the velocity extended into the wall is antisymmetric about the surface and takes the wall's velocity on it
// (Morris et al. 1997; Marrone et al. 2011 for the mirror form). In 2D omega is a scalar (about z).
#pragma once
#include "sph/boundary/BoundaryCondition.hpp"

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

} // namespace sph
