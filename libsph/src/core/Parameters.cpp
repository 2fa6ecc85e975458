// Declared parameters and their values (see sph/core/Parameters.hpp).
#include "sph/core/Parameters.hpp"
#include "sph/core/Names.hpp"

#include <algorithm>
#include <memory>
#include <sstream>

namespace sph {

namespace {

const char* typeName(ParameterSpec::Type t) {
  switch (t) {
  case ParameterSpec::Type::Number: return "a number";
  case ParameterSpec::Type::Integer: return "an integer";
  case ParameterSpec::Type::Boolean: return "a boolean";
  case ParameterSpec::Type::Choice: return "a name";
  }
  return "a value";
}

// Groups are held by pointer: ParameterValues keeps pointers to their specs while more groups register.
std::map<std::string, std::vector<std::unique_ptr<ParameterGroup>>>& table() {
  static std::map<std::string, std::vector<std::unique_ptr<ParameterGroup>>> t;
  return t;
}

} // namespace

bool ParameterRange::contains(double v) const {
  const bool low = !min || (minExclusive ? v > *min : v >= *min);
  const bool high = !max || (maxExclusive ? v < *max : v <= *max);
  return low && high;
}

std::string ParameterRange::text() const {
  std::string s;
  if (min) s += std::string(minExclusive ? "> " : ">= ") + formatNumber(*min);
  if (max) s += std::string(s.empty() ? "" : " and ") + (maxExclusive ? "< " : "<= ") + formatNumber(*max);
  return s;
}

std::string ParameterSpec::problem(const Value& v) const {
  // an integer given where a number is declared is that number
  if (type == Type::Number && std::holds_alternative<long long>(v)) return problem(Value(double(std::get<long long>(v))));
  if (v.index() != size_t(type)) return std::string("expected ") + typeName(type);
  if (type == Type::Number || type == Type::Integer) {
    const double x = type == Type::Number ? std::get<double>(v) : double(std::get<long long>(v));
    if (!range.contains(x)) return formatNumber(x) + " is out of range (valid: " + range.text() + ")";
  }
  if (type == Type::Choice && std::find(choices.begin(), choices.end(), std::get<std::string>(v)) == choices.end()) {
    const std::string& s = std::get<std::string>(v);
    const std::string near = closestMatch(s, choices);
    return "unknown value '" + s + "'" + (near.empty() ? "" : ", did you mean '" + near + "'?") +
           " (valid: " + joinNames(choices) + ")";
  }
  return "";
}

ParameterGroup& ParameterGroup::add(ParameterSpec p) {
  SPH_CHECK(std::none_of(parameters_.begin(), parameters_.end(), [&](const auto& q) { return q.name == p.name; }),
            "parameter '" << path(p.name) << "' declared twice");
  SPH_CHECK(p.problem(p.defaultValue).empty(), "default of '" << path(p.name) << "': " << p.problem(p.defaultValue));
  parameters_.push_back(std::move(p));
  return *this;
}

ParameterGroup& ParameterGroup::number(std::string name, double def, std::string description, ParameterRange range) {
  return add({std::move(name), ParameterSpec::Type::Number, def, range, {}, std::move(description)});
}
ParameterGroup& ParameterGroup::integer(std::string name, long long def, std::string description, ParameterRange range) {
  return add({std::move(name), ParameterSpec::Type::Integer, def, range, {}, std::move(description)});
}
ParameterGroup& ParameterGroup::flag(std::string name, bool def, std::string description) {
  return add({std::move(name), ParameterSpec::Type::Boolean, def, {}, {}, std::move(description)});
}
ParameterGroup& ParameterGroup::choice(std::string name, std::string def, std::vector<std::string> choices,
                                       std::string description) {
  return add({std::move(name), ParameterSpec::Type::Choice, std::move(def), {}, std::move(choices), std::move(description)});
}

void addParameterGroup(const std::string& section, ParameterGroup group) {
  auto& groups = table()[section];
  for (const auto& g : groups) {
    SPH_CHECK(group.key().empty() || g->key() != group.key(), "two parameter groups '" << group.key() << "' in " << section);
    for (const auto& p : group.parameters())
      for (const auto& q : g->parameters())
        SPH_CHECK(g->path(q.name) != group.path(p.name), "parameter '" << group.path(p.name) << "' declared twice in " << section);
  }
  groups.push_back(std::make_unique<ParameterGroup>(std::move(group)));
  std::stable_sort(groups.begin(), groups.end(), [](const auto& a, const auto& b) { return a->order() < b->order(); });
}

namespace {
std::map<std::string, std::vector<ParameterRule>>& rules() {
  static std::map<std::string, std::vector<ParameterRule>> r;
  return r;
}
} // namespace

void addParameterRule(const std::string& section, ParameterRule rule) { rules()[section].push_back(std::move(rule)); }

std::vector<UserError> checkParameterRules(const ParameterValues& values) {
  std::vector<UserError> errors;
  const auto it = rules().find(values.section());
  if (it != rules().end())
    for (const auto& rule : it->second)
      if (auto e = rule(values)) errors.push_back(std::move(*e));
  return errors;
}

std::vector<const ParameterGroup*> parameterGroups(const std::string& section) {
  std::vector<const ParameterGroup*> v;
  const auto it = table().find(section);
  if (it != table().end())
    for (const auto& g : it->second) v.push_back(g.get());
  return v;
}

ParameterValues ParameterValues::defaults(const std::string& section) {
  ParameterValues v;
  v.section_ = section;
  for (const auto* g : parameterGroups(section))
    for (const auto& p : g->parameters()) v.values_[g->path(p.name)] = {&p, p.defaultValue};
  return v;
}

void ParameterValues::set(const std::string& path, Value value) {
  const auto it = values_.find(path);
  if (it == values_.end()) {
    std::vector<std::string> names;
    for (const auto& [k, v] : values_) names.push_back(k);
    const std::string near = closestMatch(path, names);
    throw UserError("unknown " + section_ + " parameter '" + path + "'" + (near.empty() ? "" : ", did you mean '" + near + "'?"),
                    "valid: " + joinNames(names));
  }
  const ParameterSpec& spec = *it->second.first;
  if (const std::string why = spec.problem(value); !why.empty()) throw UserError(section_ + " parameter '" + path + "': " + why);
  if (spec.type == ParameterSpec::Type::Number && std::holds_alternative<long long>(value)) value = double(std::get<long long>(value));
  it->second.second = std::move(value);
}

template <class T> const T& ParameterValues::get(const std::string& path, ParameterSpec::Type type) const {
  const auto it = values_.find(path);
  SPH_CHECK(it != values_.end(), "parameter '" << path << "' is not declared in section '" << section_ << "'");
  SPH_CHECK(it->second.first->type == type, "parameter '" << path << "' is not " << typeName(type));
  return std::get<T>(it->second.second);
}

template const double& ParameterValues::get<double>(const std::string&, ParameterSpec::Type) const;
template const long long& ParameterValues::get<long long>(const std::string&, ParameterSpec::Type) const;
template const bool& ParameterValues::get<bool>(const std::string&, ParameterSpec::Type) const;
template const std::string& ParameterValues::get<std::string>(const std::string&, ParameterSpec::Type) const;

} // namespace sph
