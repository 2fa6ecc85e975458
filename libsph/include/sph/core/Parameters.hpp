// Declared parameters: the part of the code that reads a setting declares it, once, with its type, default, range
// or choices and description (the deal.II / ASPECT declare_parameters pattern).
//
// A ParameterGroup is one part's keys, under one key of a case file's section (or at the section's top level, key
// ""). Parts register their groups from their own files,
//     SPH_PARAMETERS("solver", ParameterGroup("shifting", "particle shifting", 600).flag("enabled", true, "..."));
// The case layer turns a section's groups into the schema of its file (validation, `sphRun --help-case`,
// resolvedConfig.yaml) and reads the file into a ParameterValues; the part reads its values back by dotted name,
// e.g. values.number("shifting.A"). A value read that was never declared, or with another type, is an internal
// error; ParameterValues::defaults(section) gives every default without a case (unit tests, benchmarks).
#pragma once
#include "sph/core/Error.hpp"

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace sph {

inline constexpr const char* kSolverSection = "solver";       // system/solver.yaml
inline constexpr const char* kDiffusionSection = "diffusion"; // system/diffusion.yaml

// Allowed interval of a number or integer (open or closed at each end; unbounded by default).
struct ParameterRange {
  std::optional<double> min, max;
  bool minExclusive = false, maxExclusive = false;
  ParameterRange& greaterThan(double v) { min = v; minExclusive = true; return *this; }
  ParameterRange& atLeast(double v) { min = v; minExclusive = false; return *this; }
  ParameterRange& lessThan(double v) { max = v; maxExclusive = true; return *this; }
  ParameterRange& atMost(double v) { max = v; maxExclusive = false; return *this; }
  bool contains(double v) const;
  std::string text() const; // "> 0 and <= 0.5", "" when unbounded
};

struct ParameterSpec {
  enum class Type { Number, Integer, Boolean, Choice };
  using Value = std::variant<double, long long, bool, std::string>; // in the order of Type
  std::string name;
  Type type = Type::Number;
  Value defaultValue;
  ParameterRange range;             // Number, Integer
  std::vector<std::string> choices; // Choice
  std::string description;
  // Why `v` is not a valid value ("" if it is).
  std::string problem(const Value& v) const;
};

class ParameterGroup {
public:
  // key: the mapping that holds the group's keys ("" = the section's top level); order: place in the file's
  // schema and --help-case (step modules use their step position).
  ParameterGroup(std::string key, std::string description, int order)
      : key_(std::move(key)), description_(std::move(description)), order_(order) {}
  ParameterGroup& number(std::string name, double def, std::string description, ParameterRange range = {});
  ParameterGroup& integer(std::string name, long long def, std::string description, ParameterRange range = {});
  ParameterGroup& flag(std::string name, bool def, std::string description);
  ParameterGroup& choice(std::string name, std::string def, std::vector<std::string> choices, std::string description);

  const std::string& key() const { return key_; }
  const std::string& description() const { return description_; }
  int order() const { return order_; }
  const std::vector<ParameterSpec>& parameters() const { return parameters_; }
  // "shifting.A" (or "A" at the top level)
  std::string path(const std::string& name) const { return key_.empty() ? name : key_ + "." + name; }

private:
  ParameterGroup& add(ParameterSpec p);
  std::string key_, description_;
  int order_ = 0;
  std::vector<ParameterSpec> parameters_;
};

// Registers a group of a section ("solver": system/solver.yaml); two groups with the same non-empty key, or one
// parameter declared twice, are internal errors.
void addParameterGroup(const std::string& section, ParameterGroup group);
// The groups of a section, by order.
std::vector<const ParameterGroup*> parameterGroups(const std::string& section);

// Values of every parameter of a section, by dotted path.
class ParameterValues {
public:
  using Value = ParameterSpec::Value;
  ParameterValues() = default;
  // Every declared parameter of the section at its default.
  static ParameterValues defaults(const std::string& section);

  double number(const std::string& path) const { return get<double>(path, ParameterSpec::Type::Number); }
  long long integer(const std::string& path) const { return get<long long>(path, ParameterSpec::Type::Integer); }
  bool flag(const std::string& path) const { return get<bool>(path, ParameterSpec::Type::Boolean); }
  const std::string& choice(const std::string& path) const { return get<std::string>(path, ParameterSpec::Type::Choice); }
  // Set a declared parameter; a path not declared in the section, a value of another type or out of its range or
  // choices is a UserError naming the valid ones.
  void set(const std::string& path, Value value);
  // Where a value was read from (file, line, key), for errors that involve several parameters; a value left at
  // its default has only its key.
  void setLocation(const std::string& path, ErrorLocation where) { where_[path] = std::move(where); }
  ErrorLocation location(const std::string& path) const {
    const auto it = where_.find(path);
    return it != where_.end() ? it->second : ErrorLocation{"", 0, 0, path};
  }
  // Whether the value was written in the case (a place in its file), rather than left at its default.
  bool given(const std::string& path) const { return location(path).line > 0; }
  const std::string& section() const { return section_; }

private:
  template <class T> const T& get(const std::string& path, ParameterSpec::Type type) const;
  std::string section_;
  std::map<std::string, std::pair<const ParameterSpec*, Value>> values_;
  std::map<std::string, ErrorLocation> where_;
};

// A rule that involves several parameters of a section, registered by the part that reads them (next to its
// SPH_PARAMETERS): it returns the error of an inconsistent combination, or nothing. Case loading runs every rule
// of the section, so `sphRun --validate` reports the combination with the other errors.
using ParameterRule = std::function<std::optional<UserError>(const ParameterValues&)>;
void addParameterRule(const std::string& section, ParameterRule rule);
std::vector<UserError> checkParameterRules(const ParameterValues& values);

#define SPH_PARAMETERS_CAT2(a, b) a##b
#define SPH_PARAMETERS_CAT(a, b) SPH_PARAMETERS_CAT2(a, b)
#define SPH_PARAMETERS(section, group)                                                                          \
  static const bool SPH_PARAMETERS_CAT(sph_parameters_, __LINE__) = (::sph::addParameterGroup(section, group), true)

#define SPH_PARAMETER_RULE(section, rule)                                                                      \
  static const bool SPH_PARAMETERS_CAT(sph_parameter_rule_, __LINE__) = (::sph::addParameterRule(section, rule), true)

} // namespace sph
