// Expression (see sph/core/Expression.hpp).
#include "sph/core/Expression.hpp"
#include "sph/core/Error.hpp"

#include <muParser.h>
#include <numbers>

namespace sph {

struct Expression::Parser {
  mu::Parser parser;
  double x = 0, y = 0, z = 0, t = 0;
};

namespace {
// Throws muparser's exception if the expression does not compile.
void compile(const std::string& expression, mu::Parser& p, double* x, double* y, double* z, double* t) {
  p.DefineVar("x", x);
  p.DefineVar("y", y);
  p.DefineVar("z", z);
  p.DefineVar("t", t);
  p.DefineConst("pi", std::numbers::pi);
  p.DefineConst("e", std::numbers::e);
  p.SetExpr(expression);
  p.Eval(); // muparser parses lazily: force syntax errors now
}
} // namespace

Expression::Expression(const std::string& expression) : parser_(std::make_unique<Parser>()) {
  try {
    compile(expression, parser_->parser, &parser_->x, &parser_->y, &parser_->z, &parser_->t);
  } catch (const mu::Parser::exception_type& e) {
    throw UserError("cannot parse expression '" + expression + "': " + e.GetMsg());
  }
}

Expression::~Expression() = default;

double Expression::operator()(double x, double y, double z, double t) {
  parser_->x = x;
  parser_->y = y;
  parser_->z = z;
  parser_->t = t;
  try {
    return parser_->parser.Eval();
  } catch (const mu::Parser::exception_type& e) {
    throw UserError("cannot evaluate expression '" + parser_->parser.GetExpr() + "': " + e.GetMsg());
  }
}

std::string Expression::error(const std::string& expression) {
  Parser p;
  try {
    compile(expression, p.parser, &p.x, &p.y, &p.z, &p.t);
    return {};
  } catch (const mu::Parser::exception_type& e) {
    return e.GetMsg();
  }
}

} // namespace sph
