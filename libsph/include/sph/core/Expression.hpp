// Expression: a compiled muparser expression over x, y, z, t with the constants pi and e (muparser reads the
// syntax: + - * / ^, sin, cos, exp, sqrt, ... and the ternary ?:). Case files give fields and exact solutions
// this way, and sphVerify --field the function whose derivatives it checks.
// Not copyable: the parser holds pointers to the variables. Not thread-safe: one per thread.
#pragma once
#include <memory>
#include <string>

namespace sph {

class Expression {
public:
  // Throws UserError("cannot parse expression '...': <muparser's message>") if it does not compile.
  explicit Expression(const std::string& expression);
  ~Expression();
  Expression(const Expression&) = delete;
  Expression& operator=(const Expression&) = delete;
  double operator()(double x, double y, double z, double t = 0.0);

  // Empty if the expression compiles, else muparser's message.
  static std::string error(const std::string& expression);

private:
  struct Parser;
  std::unique_ptr<Parser> parser_;
};

} // namespace sph
