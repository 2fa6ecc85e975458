// Comparison of a computed field with an exact one over every fluid particle (system/sample.yaml `analytic`):
//   e_i = |f_i - f_exact(x_i, t)|  (a vector field: the Euclidean norm of the difference),
//   RMS = sqrt(sum_i V_i e_i^2 / sum_i V_i) / scale,   max = max_i e_i / scale,
// after subtracting each field's volume-weighted fluid mean when zeroMean is set (a pressure known up to a
// constant). The result has the shape of a line deviation, so that deviation.md lists both.
#pragma once
#include "sph/app/LineSampler.hpp"

#include <optional>

namespace sph {

// The located error when the cloud has no field of that name and kind (scalar or vector, as the expression is).
template <int D> std::optional<UserError> comparisonFieldProblem(const AnalyticComparison& cmp, const ParticleCloud<D>& cloud);

// Throws comparisonFieldProblem's error if there is one.
template <int D>
LineDeviation compareWithExact(const AnalyticComparison& cmp, const ParticleCloud<D>& cloud, const std::vector<char>& isFluid,
                               double time, double scale);

} // namespace sph
