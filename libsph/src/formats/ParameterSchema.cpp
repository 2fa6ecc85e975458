// Declared parameters as YAML schemas (see sph/formats/ParameterSchema.hpp).
#include "sph/formats/ParameterSchema.hpp"

namespace sph::yaml {

namespace {

Spec specOf(const ParameterSpec& p) {
  auto ranged = [&](Spec s) {
    if (p.range.min) p.range.minExclusive ? s.greaterThan(*p.range.min) : s.atLeast(*p.range.min);
    if (p.range.max) p.range.maxExclusive ? s.lessThan(*p.range.max) : s.atMost(*p.range.max);
    return s;
  };
  switch (p.type) {
  case ParameterSpec::Type::Number: return ranged(Spec::number());
  case ParameterSpec::Type::Integer: return ranged(Spec::integer());
  case ParameterSpec::Type::Boolean: return Spec::boolean();
  case ParameterSpec::Type::Choice: return Spec::oneOf(p.choices);
  }
  return Spec::any();
}

YAML::Node defaultOf(const ParameterSpec& p) {
  return std::visit([](const auto& v) { return toNode(v); }, p.defaultValue);
}

std::optional<ParameterSpec::Value> valueOf(const YAML::Node& n, ParameterSpec::Type type) {
  switch (type) {
  case ParameterSpec::Type::Number:
    if (double d; parseDouble(n, d)) return d;
    break;
  case ParameterSpec::Type::Integer:
    if (long long i; parseInt(n, i)) return i;
    break;
  case ParameterSpec::Type::Boolean:
    if (bool b; parseBool(n, b)) return b;
    break;
  case ParameterSpec::Type::Choice:
    if (n.IsScalar()) return n.Scalar();
    break;
  }
  return std::nullopt;
}

} // namespace

Schema parameterSchema(const std::string& section) {
  Schema s;
  for (const ParameterGroup* g : parameterGroups(section)) {
    Schema part;
    Schema& target = g->key().empty() ? s : part;
    for (const auto& p : g->parameters()) target.add(SchemaKey{p.name, specOf(p), false, defaultOf(p), p.description});
    if (!g->key().empty()) s.optional(g->key(), Spec::mapping(part), YAML::Node(YAML::NodeType::Map), g->description());
  }
  return s;
}

ParameterValues readParameters(const YAML::Node& document, const std::string& section, const std::string& file) {
  ParameterValues values = ParameterValues::defaults(section);
  for (const ParameterGroup* g : parameterGroups(section)) {
    const YAML::Node map = g->key().empty() ? document : (document.IsMap() ? document[g->key()] : YAML::Node());
    if (!map.IsDefined() || !map.IsMap()) continue;
    for (const auto& p : g->parameters()) {
      const YAML::Node n = map[p.name];
      if (!n.IsDefined()) continue;
      const auto v = valueOf(n, p.type);
      if (v && p.problem(*v).empty()) {
        values.set(g->path(p.name), *v);
        // a default the schema filled in has no place in the file (its mark is 0:0, where no value can stand)
        const bool fromFile = n.Mark().line > 0 || n.Mark().column > 0;
        values.setLocation(g->path(p.name), {file, fromFile ? n.Mark().line + 1 : 0, fromFile ? n.Mark().column + 1 : 0,
                                             g->path(p.name)});
      }
    }
  }
  return values;
}

} // namespace sph::yaml
