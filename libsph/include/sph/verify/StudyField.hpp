// StudyField: the function whose derivatives the accuracy study checks, with its exact derivatives.
//
// Quantities: "value", "laplacian", the first derivatives "x", "y", "z" and the second "dxx", "dyy", "dzz", "dxy",
// "dyz", "dzx" (the component names of the operator kinds, see studyQuantities()).
//   sineField()        sin(pi x) sin(pi y) [sin(pi z)], the seed's field, derivatives in closed form;
//   expressionField()  a muparser expression in x, y, z (sph/core/Expression.hpp), derivatives by sixth-order
//                      central differences of the expression with step s:
//                        f'  ~ (-f_-3 + 9 f_-2 - 45 f_-1 + 45 f_1 - 9 f_2 + f_3) / (60 s),
//                        f'' ~ (2 f_-3 - 27 f_-2 + 270 f_-1 - 490 f_0 + 270 f_1 - 27 f_2 + 2 f_3) / (180 s^2),
//                      mixed derivatives as the first-derivative formula applied twice. Truncation O(s^6 f^(8)),
//                      round-off about 1e-16 |f| / s^2: with s = 2e-3 of the cloud's extent (sphVerify) both stay
//                      below 1e-9 |f| for fields that vary on scales above 1 % of the extent.
// An expression field is not thread-safe (the parser holds its variables).
#pragma once
#include <Eigen/Core>

#include <memory>
#include <string>

namespace sph {

class StudyField {
public:
  virtual ~StudyField() = default;
  virtual double value(const Eigen::VectorXd& x) const = 0;
  virtual double exact(const std::string& quantity, const Eigen::VectorXd& x) const = 0;
  virtual std::string describe() const = 0;
};

std::unique_ptr<StudyField> sineField();
// Throws UserError when the expression does not compile.
std::unique_ptr<StudyField> expressionField(const std::string& expression, double step);

} // namespace sph
