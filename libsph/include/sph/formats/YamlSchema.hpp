// YamlSchema: a small declarative validator for YAML configuration mappings.
//
// A Schema lists the keys a mapping may hold; each key has a Spec (its type: bool, int, number, string,
// enum of strings, list of X, nested mapping, or free-form map name -> X), whether it is required, an
// optional default and a one-line description. Numbers may carry a range, lists a fixed length, and any
// spec a custom check (e.g. "compiles as an expression").
//
// Schema::validate walks a parsed node, appends one located UserError per problem (unknown key, wrong
// type, out of range, unknown enum value, missing required key, duplicate key) and fills the defaults of
// absent optional keys *into the node itself*, so the same node afterwards is the resolved configuration
// (user values keep their source marks, defaults are appended). Errors are `file:line:col: key.path: msg`
// with 1-based line/column from yaml-cpp's 0-based marks.
//
// loadYamlFile turns a missing file, a tab used for indentation or a YAML syntax error into the same kind of
// located error.
#pragma once
#include "sph/core/Error.hpp"
#include "sph/core/Names.hpp"

#include <yaml-cpp/yaml.h>

#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace sph::yaml {

using Errors = std::vector<UserError>;

// 1-based location of a node (line/column 0 when the node carries no mark).
ErrorLocation locate(const YAML::Node& node, const std::string& file, const std::string& key);

// Parse a YAML file. On an unreadable file, a tab used for indentation (checkIndentation) or a syntax error,
// appends located errors and returns nullopt. An empty file yields an empty mapping.
std::optional<YAML::Node> loadYamlFile(const std::string& path, Errors& errors);

// YAML forbids tabs in indentation, and yaml-cpp accepts some tab-indented text (or reports it as an unrelated
// syntax error). Appends one error per line of `text` whose leading whitespace holds a tab, at that tab's
// 1-based line:column: `file:line:col: tab used for indentation (YAML forbids tabs; use spaces)`. Still accepted,
// as YAML allows: tabs after the first non-blank character (inside a value, between a key and its value, in a
// comment), whitespace-only lines, comment-only lines (`\t# note`), the content of block scalars (`|`, `>`)
// after their indentation, and the continuation lines of an unclosed quoted scalar or flow collection.
// Returns true when no error was appended.
bool checkIndentation(const std::string& text, const std::string& file, Errors& errors);

// Strict scalar conversions (whole string must parse; numbers must be finite). Return false on failure.
bool parseBool(const YAML::Node& n, bool& out);
bool parseInt(const YAML::Node& n, long long& out);
bool parseDouble(const YAML::Node& n, double& out);

// Short human description of a node's type/value for messages: "'abc'", "a list", "a mapping", "nothing".
std::string describeNode(const YAML::Node& n);

// Closest candidate by edit distance (empty if nothing is close enough) and "a, b, c" joining (sph/core/Names.hpp).
using sph::closestMatch;
using sph::joinNames;

// A default value as a node: numbers in shortest round-trip form ("0.2", not "0.20000000000000001"),
// lists in flow style ("[0, 0]").
YAML::Node numberNode(double v);
template <class T> YAML::Node toNode(const T& v) {
  if constexpr (std::is_floating_point_v<T>) {
    return numberNode(double(v));
  } else if constexpr (requires { v.begin(); v.end(); typename T::value_type; } && !std::is_convertible_v<T, std::string> &&
                       !std::is_same_v<T, YAML::Node>) {
    YAML::Node n(YAML::NodeType::Sequence);
    for (const auto& e : v) n.push_back(toNode(typename T::value_type(e)));
    n.SetStyle(YAML::EmitterStyle::Flow);
    return n;
  } else {
    return YAML::Node(v);
  }
}

class Schema;

// The type (and constraints) of one value.
class Spec {
public:
  enum class Kind { Bool, Int, Double, String, Enum, List, Mapping, Dict, Any };
  // Extra validation after the type check passed; append errors located at `where`.
  using Check = std::function<void(const YAML::Node& value, const ErrorLocation& where, Errors& errors)>;

  static Spec boolean();
  static Spec integer();
  static Spec number();
  static Spec string();
  static Spec oneOf(std::vector<std::string> choices);
  static Spec listOf(Spec element);
  static Spec mapping(Schema schema);
  static Spec dictOf(Spec value); // free-form keys (names), each value checked against `value`
  static Spec any();

  // Numeric range (Int and Double).
  Spec& greaterThan(double v);
  Spec& atLeast(double v);
  Spec& lessThan(double v);
  Spec& atMost(double v);
  // Exact list length (List); negative = any.
  Spec& length(int n);
  Spec& check(Check c);

  Kind kind() const { return kind_; }
  const std::vector<std::string>& choices() const { return choices_; }
  const Schema* schema() const { return schema_.get(); }
  const Spec* element() const { return element_.get(); }
  // "a number > 0", "one of: a, b", "a list of 2 numbers", ...
  std::string typeName() const;

  // Check `value` (a handle into the tree: nested defaults are filled in place).
  void validate(YAML::Node value, const std::string& file, const std::string& key, Errors& errors) const;

private:
  explicit Spec(Kind k) : kind_(k) {}
  std::string rangeText() const;
  bool checkRange(double v, const ErrorLocation& where, Errors& errors) const;

  Kind kind_;
  std::vector<std::string> choices_;
  std::shared_ptr<const Spec> element_;
  std::shared_ptr<const Schema> schema_;
  std::optional<double> min_, max_;
  bool minExclusive_ = false, maxExclusive_ = false;
  int length_ = -1;
  std::vector<Check> checks_;
};

// One key of a mapping.
struct SchemaKey {
  std::string name;
  Spec spec;
  bool required = false;
  std::optional<YAML::Node> defaultValue; // filled in when the key is absent
  std::string description;
};

// The keys a mapping may hold.
class Schema {
public:
  Schema& required(std::string name, Spec spec, std::string description);
  Schema& optional(std::string name, Spec spec, std::string description); // absent stays absent
  template <class T> Schema& optional(std::string name, Spec spec, const T& defaultValue, std::string description) {
    return add(SchemaKey{std::move(name), std::move(spec), false, toNode(defaultValue), std::move(description)});
  }
  Schema& add(SchemaKey key);

  const std::vector<SchemaKey>& keys() const { return keys_; }
  const SchemaKey* find(const std::string& name) const;
  std::vector<std::string> keyNames() const;

  // Validate a mapping node; `keyPath` is the dotted prefix of its keys ("controlDict"). A null node is
  // treated as an empty mapping (and becomes one, so defaults can be filled).
  void validate(YAML::Node node, const std::string& file, const std::string& keyPath, Errors& errors) const;

  // Human-readable reference of the keys (name, type, default, description), indented by `indent`.
  void describe(std::ostream& os, int indent = 0) const;

private:
  std::vector<SchemaKey> keys_;
};

} // namespace sph::yaml
