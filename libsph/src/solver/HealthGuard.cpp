// Per-step health checks of an ISPH run (see sph/solver/HealthGuard.hpp).
#include "sph/solver/HealthGuard.hpp"
#include "sph/core/Parameters.hpp"

#include <cmath>
#include <functional>
#include <numbers>
#include <sstream>

namespace sph {

SPH_PARAMETERS(kSolverSection,
               ParameterGroup("", "health guard", 900)
                   .number("maxSpeedFactor", 100.0,
                           "health guard: stop if max |u| exceeds this factor times the reference velocity",
                           ParameterRange().greaterThan(1)));

template <int D> std::pair<int, int> defaultNeighbourBounds(double radius, double dx) {
  const double ball = D == 2 ? std::numbers::pi * radius * radius : 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  const double lattice = ball / std::pow(dx, D);
  return {(D + 1) * (D + 2) / 2, int(std::ceil(3.0 * lattice))};
}

template <int D>
HealthVerdict checkHealth(const ParticleCloud<D>& cloud, const std::vector<char>& isFluid, const Box<D>& domain,
                          const StepInfo& info, const HealthLimits& lim) {
  const Index n = cloud.size();
  const auto& u = cloud.vector("velocity");
  const auto& p = cloud.scalar("pressure");
  HealthVerdict v;
  v.hint = "try a smaller cfl or deltaT";
  std::ostringstream head;
  head << "step " << info.step << " (t = " << info.time << "): ";

  // A per-particle check: `bad(i)` true for offenders, `what(i)` the value shown for the first one.
  auto particles = [&](const std::string& field, const std::function<bool(Index)>& bad,
                       const std::function<std::string(Index)>& what) {
    for (Index i = 0; i < n; ++i)
      if (isFluid[size_t(i)] && bad(i)) v.offenders.push_back(i);
    if (v.offenders.empty()) return false;
    const Index i = v.offenders.front();
    std::ostringstream m;
    const Eigen::IOFormat oneLine(Eigen::StreamPrecision, Eigen::DontAlignCols, " ", " ");
    m << head.str() << field << " is not healthy at particle " << i << " (x = " << cloud.x(i).transpose().format(oneLine) << ", "
      << what(i) << ") and " << v.offenders.size() - 1 << " more";
    v.field = field;
    v.message = m.str();
    return true;
  };
  auto number = [](const std::string& name, double x) {
    std::ostringstream s;
    s << name << " = " << x;
    return s.str();
  };
  if (particles("velocity", [&](Index i) { return !u.row(i).allFinite(); }, [&](Index i) { return number("|u|", u.row(i).norm()); }))
    return v;
  if (particles("pressure", [&](Index i) { return !std::isfinite(p[i]); }, [&](Index i) { return number("p", p[i]); }))
    return v;
  if (particles("position", [&](Index i) { return !cloud.x(i).allFinite(); }, [&](Index) { return std::string("not finite"); }))
    return v;
  if (lim.maxSpeed > 0 &&
      particles("velocity", [&](Index i) { return u.row(i).norm() > lim.maxSpeed; },
                [&](Index i) { return number("|u|", u.row(i).norm()) + ", " + number("bound", lim.maxSpeed); }))
    return v;
  auto outside = [&](Index i) {
    for (int d = 0; d < D; ++d) {
      const double x = cloud.position(i, d), tol = domain.periodic[d] ? 0.0 : lim.spacing;
      if (domain.periodic[d] ? (x < domain.lo[d] || x >= domain.hi[d]) : (x < domain.lo[d] - tol || x > domain.hi[d] + tol))
        return true;
    }
    return false;
  };
  if (particles("position (outside the domain)", outside, [&](Index) { return std::string("outside"); })) return v;
  if (!info.neighbourCount.empty()) {
    auto count = [&](Index i) { return info.neighbourCount[size_t(i)]; };
    if (particles("neighbour count",
                  [&](Index i) {
                    const bool truncated = !info.truncatedSupport.empty() && info.truncatedSupport[size_t(i)];
                    return (count(i) < lim.minNeighbours && !truncated) || count(i) > lim.maxNeighbours;
                  },
                  [&](Index i) {
                    return std::to_string(count(i)) + " neighbours, bounds [" + std::to_string(lim.minNeighbours) + ", " +
                           std::to_string(lim.maxNeighbours) + "]";
                  })) {
      if (count(v.offenders.front()) < lim.minNeighbours)
        v.hint = "too few neighbours for a second-order local fit: raise schemes.hOverDx, or remove isolated particles";
      else v.hint = "particles cluster: try a smaller cfl or deltaT, and check the geometry for duplicate particles";
      return v;
    }
  }
  double volume = 0;
  for (Index i = 0; i < n; ++i)
    if (isFluid[size_t(i)]) volume += cloud.volume[i];
  auto sum = [&](const std::string& field, double value) {
    v.field = field;
    std::ostringstream m;
    m << head.str() << field << " is not healthy (sum = " << value << ")";
    v.message = m.str();
  };
  if (!std::isfinite(info.kineticEnergy)) sum("kinetic energy", info.kineticEnergy);
  else if (!std::isfinite(volume)) sum("volume", volume);
  else if (!info.ppeConverged && !(info.ppeResidual <= lim.maxPpeResidual)) {
    v.field = "pressure (PPE did not converge)";
    v.hint = "raise solver.ppe.maxIterations, or try a smaller cfl or deltaT";
    std::ostringstream m;
    m << head.str() << v.field << " is not healthy (PPE residual " << info.ppeResidual << " after " << info.ppeIterations
      << " iterations)";
    v.message = m.str();
  }
  return v;
}

template std::pair<int, int> defaultNeighbourBounds<2>(double, double);
template std::pair<int, int> defaultNeighbourBounds<3>(double, double);
template HealthVerdict checkHealth<2>(const ParticleCloud<2>&, const std::vector<char>&, const Box<2>&, const StepInfo&, const HealthLimits&);
template HealthVerdict checkHealth<3>(const ParticleCloud<3>&, const std::vector<char>&, const Box<3>&, const StepInfo&, const HealthLimits&);

} // namespace sph
