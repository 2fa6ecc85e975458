// FreeSlipWall<D>: a fixed wall without shear (a symmetry plane, or a wall whose boundary layer is not resolved).
//
//   u_w = u_m - 2 (u_m . n) n,   n = (x_w - b) / |x_w - b|
// The normal component is antisymmetric about the surface (zero on it), the tangential one symmetric (zero
// normal derivative). a(b) = 0 in the pressure condition: the centripetal acceleration of fluid sliding along a
// curved free-slip wall, |u_t|^2 / R, is neglected there.
#include "sph/boundary/BoundaryConditionTable.hpp"

namespace sph {

template <int D> class FreeSlipWall : public BoundaryCondition<D> {
public:
  static std::vector<BoundaryParameter> parameters() { return {}; }
  explicit FreeSlipWall(const BoundaryValues&) {}
  void setUp(WallPoints<D>& w) const override;
  void extendVelocity(const WallPoints<D>& w, const std::vector<Vec<D>>& mirrorVelocity,
                      std::vector<Vec<D>>& out) const override;
};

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

SPH_BOUNDARY_CONDITION(FreeSlipWall, "slipWall", "free-slip wall: no normal flow, no shear");

} // namespace sph
