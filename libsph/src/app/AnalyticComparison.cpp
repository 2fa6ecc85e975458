// Comparison with an exact field (see sph/app/AnalyticComparison.hpp).
#include "sph/app/AnalyticComparison.hpp"

#include <cmath>

namespace sph {

template <int D> std::optional<UserError> comparisonFieldProblem(const AnalyticComparison& cmp, const ParticleCloud<D>& cloud) {
  const bool vector = cmp.exact.isVector;
  if (vector ? cloud.hasVector(cmp.field) : cloud.hasScalar(cmp.field)) return std::nullopt;
  return UserError(cmp.whereField, "no " + std::string(vector ? "vector" : "scalar") + " field '" + cmp.field +
                                       "' to compare with " + std::to_string(cmp.exact.components.size()) + " expression(s)",
                   "fields of this case: velocity (vector), pressure (scalar)");
}

template <int D>
LineDeviation compareWithExact(const AnalyticComparison& cmp, const ParticleCloud<D>& cloud, const std::vector<char>& isFluid,
                               double time, double scale) {
  if (auto problem = comparisonFieldProblem<D>(cmp, cloud)) throw *problem;
  const bool vector = cmp.exact.isVector;
  const Index n = cloud.size();
  const int components = vector ? D : 1;
  Eigen::MatrixXd computed(n, components), exact(n, components);
  for (int c = 0; c < components; ++c) {
    computed.col(c) = vector ? Eigen::VectorXd(cloud.vector(cmp.field).col(c)) : cloud.scalar(cmp.field);
    exact.col(c) = evaluateExpression<D>(cmp.exact.components[size_t(c)].value, cloud, time, cmp.exact.components[size_t(c)].where);
  }
  double volume = 0;
  Eigen::RowVectorXd meanComputed = Eigen::RowVectorXd::Zero(components), meanExact = Eigen::RowVectorXd::Zero(components);
  for (Index i = 0; i < n; ++i)
    if (isFluid[size_t(i)]) {
      volume += cloud.volume[i];
      meanComputed += cloud.volume[i] * computed.row(i);
      meanExact += cloud.volume[i] * exact.row(i);
    }
  LineDeviation d{cmp.name + " (all fluid particles)"};
  if (!(volume > 0)) return d;
  if (!cmp.zeroMean) meanComputed.setZero(), meanExact.setZero();
  else meanComputed /= volume, meanExact /= volume;
  double s2 = 0;
  for (Index i = 0; i < n; ++i)
    if (isFluid[size_t(i)]) {
      const double e = ((computed.row(i) - meanComputed) - (exact.row(i) - meanExact)).norm();
      s2 += cloud.volume[i] * e * e;
      d.max = std::max(d.max, e / scale);
      ++d.points;
    }
  d.rms = std::sqrt(s2 / volume) / scale;
  return d;
}

template std::optional<UserError> comparisonFieldProblem<2>(const AnalyticComparison&, const ParticleCloud<2>&);
template std::optional<UserError> comparisonFieldProblem<3>(const AnalyticComparison&, const ParticleCloud<3>&);
template LineDeviation compareWithExact<2>(const AnalyticComparison&, const ParticleCloud<2>&, const std::vector<char>&, double, double);
template LineDeviation compareWithExact<3>(const AnalyticComparison&, const ParticleCloud<3>&, const std::vector<char>&, double, double);

} // namespace sph
