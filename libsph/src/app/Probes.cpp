// Point and front probes (see sph/app/Probes.hpp).
#include "sph/app/Probes.hpp"
#include "sph/case/Geometry.hpp"
#include "sph/operators/PointInterpolation.hpp"

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace sph {

template <int D> Probes<D>::Probes(const Case& c, double h) : case_(c), settings_(c.sample.probes), h_(h), dx_(c.spacing()) {
  for (const auto& p : settings_.points) {
    Vec<D> x;
    for (int k = 0; k < D; ++k) x[k] = p.position[size_t(k)];
    points_.push_back(x);
  }
}

template <int D> std::vector<UserError> Probes<D>::fieldProblems(const ParticleCloud<D>& cloud) const {
  std::vector<UserError> bad;
  for (const auto& p : settings_.points)
    if (!cloud.hasScalar(p.field) && !cloud.hasVector(p.field))
      bad.emplace_back(p.whereField, "probe '" + p.name + "': field '" + p.field + "' is not produced by this case");
  return bad;
}

template <int D> void Probes<D>::open(std::optional<double> resumeTime) {
  if (empty()) return;
  const std::string path = case_.path("postProcessing/probes.csv");
  std::string kept;
  if (resumeTime) { // keep the header and the rows up to the checkpoint's time
    std::ifstream in(path);
    std::string line;
    for (bool header = true; std::getline(in, line); header = false) {
      if (!header && !(std::strtod(line.c_str(), nullptr) <= *resumeTime + 1e-12)) break;
      kept += line + "\n";
    }
  }
  out_.open(path, std::ios::trunc);
  if (kept.empty()) {
    out_ << "time";
    for (const auto& p : settings_.points) out_ << ',' << p.name;
    for (const auto& f : settings_.fronts) out_ << ',' << f.name;
    out_ << '\n';
  } else {
    out_ << kept;
    next_ = *resumeTime + settings_.interval;
  }
  out_ << std::setprecision(9);
}

template <int D> std::vector<double> Probes<D>::fronts(const ParticleCloud<D>& cloud, const std::vector<char>& isFluid) const {
  std::vector<double> out;
  for (const auto& f : settings_.fronts) {
    Vec<D> a, d;
    for (int k = 0; k < D; ++k) { a[k] = f.start[size_t(k)]; d[k] = f.direction[size_t(k)]; }
    double best = -std::numeric_limits<double>::infinity();
    for (Index i = 0; i < cloud.size(); ++i) {
      if (!isFluid[size_t(i)]) continue;
      const Vec<D> r = cloud.x(i) - a;
      const double along = r.dot(d);
      if ((r - along * d).norm() < f.width) best = std::max(best, along);
    }
    out.push_back(std::isfinite(best) ? best + 0.5 * dx_ : std::numeric_limits<double>::quiet_NaN());
  }
  return out;
}

template <int D> void Probes<D>::sample(double t, const ParticleCloud<D>& cloud, const std::vector<char>& isFluid) {
  if (empty() || t < next_ - 1e-9 * std::max(settings_.interval, 1e-300)) return;
  next_ = t + settings_.interval;
  out_ << t;
  if (!points_.empty()) {
    const std::vector<char> all(size_t(cloud.size()), 1);
    const auto pi = buildPointInterpolation<D>(cloud, domainBox<D>(case_), all, points_, case_.schemes.kernel, h_,
                                               case_.sample.interpolationOrder);
    for (size_t k = 0; k < settings_.points.size(); ++k) {
      const auto& p = settings_.points[k];
      const Eigen::VectorXd f = cloud.hasVector(p.field) ? Eigen::VectorXd(cloud.vector(p.field).col(std::min(p.component, D - 1)))
                                                         : cloud.scalar(p.field);
      out_ << ',' << pi.apply(Index(k), f);
    }
  }
  for (double f : fronts(cloud, isFluid)) out_ << ',' << f;
  out_ << '\n';
}

template class Probes<2>;
template class Probes<3>;

} // namespace sph
