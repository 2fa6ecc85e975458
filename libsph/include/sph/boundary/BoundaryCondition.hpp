// BoundaryCondition<D>: what a marker type does at its wall particles.
//
// Wall particles are fixed. Each carries the closest point b of the boundary surface (the cloud's vector field
// "boundaryPoint", filled by the geometry: box faces, circles, spheres, cylinders, particle files with normals).
// Its mirror point m = 2 b - x lies in the fluid at the same distance from the surface, and fluid values there are
// interpolated by linear-exact MLS (sph/operators/PointInterpolation.hpp). Reflection through the closest point
// treats curved walls and corners alike: behind a convex corner of a box the closest point is the corner itself, so
// the particle is reflected through it; along a concave boundary (a container's circle) the mirror lies on the
// normal through b, at radius 2 R - r.
//
// A model
//  - gives the wall's velocity U(b) and acceleration a(b) at its boundary points (constant in time: walls do
//    not move, a rotating cylinder is a fixed ring of particles carrying a tangential velocity), and
//  - extends the velocity to its wall particles from the velocity u_m interpolated at their mirror points.
// Its rows of the pressure Poisson equation are the Neumann ties
//     p_w - p(m) = rho (g - a(b)) . (x_w - m),
// the normal momentum balance dp/dn = rho (g - Du/Dt) . n for fluid that moves with the wall at the wall (the
// viscous term of the balance is neglected, as in Adami et al. 2012 and Marrone et al. 2011).
//
// Models are declared once in the boundary-condition table (BoundaryConditionTable.hpp) with their name,
// description and parameters; a marker's `type` in constant/geometry.yaml names one.
#pragma once
#include "sph/core/Types.hpp"

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace sph {

// The wall particles one model owns, in the solver's order.
template <int D> struct WallPoints {
  std::vector<Index> particle;                 // particle index of each owned wall particle
  std::vector<Vec<D>> position, boundaryPoint; // x_w and its closest boundary point b
  std::vector<Vec<D>> velocity, acceleration;  // U(b), a(b): filled by BoundaryCondition::setUp
  size_t size() const { return particle.size(); }
};

template <int D> class BoundaryCondition {
public:
  virtual ~BoundaryCondition() = default;
  // Fill w.velocity and w.acceleration (one entry per owned particle) from the boundary points.
  virtual void setUp(WallPoints<D>& w) const = 0;
  // mirrorVelocity[k]: the fluid velocity interpolated at the mirror point of owned particle k; returns through
  // `out[k]` the velocity the wall particle carries.
  virtual void extendVelocity(const WallPoints<D>& w, const std::vector<Vec<D>>& mirrorVelocity,
                              std::vector<Vec<D>>& out) const = 0;
};

// A declared parameter: `components` numbers (0: D numbers, a point or a velocity; -1: a rotation, one number in
// 2D and three in 3D).
struct BoundaryParameter {
  std::string name;
  int components = 0;
  std::string description;
};
// The parameter values a marker gives (name -> numbers); absent parameters are zero.
using BoundaryValues = std::map<std::string, std::vector<double>>;

// How many numbers p takes, as listings and the case reference say it: "2 numbers", "D numbers", ...
inline std::string parameterLengthText(const BoundaryParameter& p) {
  return p.components > 0 ? std::to_string(p.components) + (p.components == 1 ? " number" : " numbers")
         : p.components == 0 ? "D numbers"
                             : "a number in 2D, 3 numbers in 3D";
}

// Number of values of parameter p in dimension D.
inline int parameterLength(const BoundaryParameter& p, int dim) {
  return p.components > 0 ? p.components : p.components == 0 ? dim : (dim == 2 ? 1 : 3);
}

} // namespace sph
