// navierSlipWall: a fixed wall with Navier's slip condition, u_t = lambda du_t/dn on the wall (Navier 1823;
// lambda the slip length). lambda = 0 is the no-slip wall, lambda -> infinity the free-slip wall.
//
// With the mirror point m at distance d from the boundary point b, and u_m the fluid velocity there, the linear
// profile between b and m that satisfies the condition has the wall value
//     u_t(b) = lambda / (lambda + d) u_m,t,
// and the wall particle (at distance d behind the wall) carries the extension of that profile,
//     u_w = 2 u_t(b) - u_m,t - u_m,n n     (n = (x_w - b) / |x_w - b|: no flow through the wall).
// a(b) = 0 in the pressure condition, as for the other fixed walls.
//
// A boundary-condition plugin: its model registers itself into libsph's boundary-condition table when the library
// is loaded (SPH_BOUNDARY_CONDITION); a case names it with `libs: [NavierSlipWall]` in system/controlDict.yaml and
// `type: navierSlipWall` on a marker. The Poiseuille channel with slip on both walls is its analytic check,
// u(y) = g / (2 nu) (y (H - y) + lambda H) (tests/regression/CaseRegressionTest.cpp).
#include "sph/boundary/BoundaryConditionTable.hpp"
#include "sph/plugin/PluginApi.hpp"

namespace {

template <int D> class NavierSlipWall final : public sph::BoundaryCondition<D> {
public:
  static std::vector<sph::BoundaryParameter> parameters() {
    return {{"slipLength", 1, "navierSlipWall: Navier slip length lambda >= 0 (0: no slip)"}};
  }
  explicit NavierSlipWall(const sph::BoundaryValues& v) {
    const auto it = v.find("slipLength");
    lambda_ = it == v.end() || it->second.empty() ? 0.0 : it->second[0];
    if (!(lambda_ >= 0)) throw sph::UserError("navierSlipWall: slipLength must be >= 0");
  }
  void setUp(sph::WallPoints<D>& w) const override {
    w.velocity.assign(w.size(), sph::Vec<D>::Zero());
    w.acceleration.assign(w.size(), sph::Vec<D>::Zero());
  }
  void extendVelocity(const sph::WallPoints<D>& w, const std::vector<sph::Vec<D>>& mirrorVelocity,
                      std::vector<sph::Vec<D>>& out) const override {
    for (size_t k = 0; k < w.size(); ++k) {
      const sph::Vec<D> r = w.position[k] - w.boundaryPoint[k];
      const double d = r.norm();
      const sph::Vec<D> n = r / d;
      const sph::Vec<D>& um = mirrorVelocity[k];
      const sph::Vec<D> normal = um.dot(n) * n, tangential = um - normal;
      const double wallFraction = lambda_ + d > 0 ? lambda_ / (lambda_ + d) : 0.0;
      out[k] = (2.0 * wallFraction - 1.0) * tangential - normal;
    }
  }

private:
  double lambda_ = 0;
};

} // namespace

SPH_BOUNDARY_CONDITION(NavierSlipWall, "navierSlipWall", "fixed wall with Navier slip: u_t = slipLength du_t/dn");

// The model registered itself above (into the boundary-condition table, not the operator registry).
SPH_PLUGIN(NavierSlipWall)
void sph_register_NavierSlipWall(sph::Registry&) {}
