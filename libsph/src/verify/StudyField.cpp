// Study fields (see sph/verify/StudyField.hpp).
#include "sph/verify/StudyField.hpp"
#include "sph/core/Error.hpp"
#include "sph/core/Expression.hpp"
#include "sph/verify/AccuracyStudy.hpp"

#include <array>

namespace sph {

namespace {

class SineField final : public StudyField {
public:
  double value(const Eigen::VectorXd& x) const override { return studyFieldExact("value", x); }
  double exact(const std::string& q, const Eigen::VectorXd& x) const override { return studyFieldExact(q, x); }
  std::string describe() const override { return "sin(pi x) sin(pi y) [sin(pi z)]"; }
};

class ExpressionField final : public StudyField {
public:
  ExpressionField(const std::string& expression, double step) : text_(expression), f_(expression), s_(step) {
    if (!(step > 0)) throw UserError("expression field: the difference step must be positive");
  }
  double value(const Eigen::VectorXd& x) const override { return at(x); }
  double exact(const std::string& q, const Eigen::VectorXd& x) const override {
    if (q == "value") return at(x);
    if (q == "laplacian") {
      double s = 0;
      for (int a = 0; a < int(x.size()); ++a) s += second(x, a);
      return s;
    }
    if (q.size() == 1) return first(x, axis(q[0], x));
    if (q.size() == 3 && q[0] == 'd') {
      const int a = axis(q[1], x), b = axis(q[2], x);
      if (a == b) return second(x, a);
      Eigen::VectorXd y = x;
      double sum = 0;
      for (int k = 0; k < 6; ++k) {
        y[b] = x[b] + kOffsets[size_t(k)] * s_;
        sum += kFirst[size_t(k)] * first(y, a);
      }
      return sum / (60.0 * s_);
    }
    throw InternalError("unknown study quantity '" + q + "'");
  }
  std::string describe() const override { return text_; }

private:
  static constexpr std::array<double, 6> kOffsets{-3, -2, -1, 1, 2, 3};
  static constexpr std::array<double, 6> kFirst{-1, 9, -45, 45, -9, 1};
  static constexpr std::array<double, 7> kSecond{2, -27, 270, -490, 270, -27, 2};

  int axis(char c, const Eigen::VectorXd& x) const {
    const int a = c - 'x';
    SPH_CHECK(a >= 0 && a < int(x.size()), "no axis '" << c << "' in " << x.size() << "D");
    return a;
  }
  double at(const Eigen::VectorXd& x) const { return f_(x[0], x[1], x.size() > 2 ? x[2] : 0.0); }
  double first(const Eigen::VectorXd& x, int a) const {
    Eigen::VectorXd y = x;
    double sum = 0;
    for (int k = 0; k < 6; ++k) {
      y[a] = x[a] + kOffsets[size_t(k)] * s_;
      sum += kFirst[size_t(k)] * at(y);
    }
    return sum / (60.0 * s_);
  }
  double second(const Eigen::VectorXd& x, int a) const {
    Eigen::VectorXd y = x;
    double sum = 0;
    for (int k = -3; k <= 3; ++k) {
      y[a] = x[a] + k * s_;
      sum += kSecond[size_t(k + 3)] * at(y);
    }
    return sum / (180.0 * s_ * s_);
  }

  std::string text_;
  mutable Expression f_;
  double s_;
};

} // namespace

std::unique_ptr<StudyField> sineField() { return std::make_unique<SineField>(); }

std::unique_ptr<StudyField> expressionField(const std::string& expression, double step) {
  return std::make_unique<ExpressionField>(expression, step);
}

} // namespace sph
