// YamlSchema: type checks, range checks, unknown/missing keys and default filling for YAML mappings.
#include "sph/core/Names.hpp"
#include "sph/formats/YamlSchema.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <set>
#include <sstream>

namespace sph::yaml {

namespace {

std::string childKey(const std::string& prefix, const std::string& name) {
  return prefix.empty() ? name : prefix + "." + name;
}

// "unknown X 'word'" plus ", did you mean 'y'?" when a candidate is close.
std::string unknownMessage(const std::string& what, const std::string& word, const std::vector<std::string>& valid) {
  std::string m = "unknown " + what + " '" + word + "'";
  const std::string near = closestMatch(word, valid);
  if (!near.empty()) m += ", did you mean '" + near + "'?";
  return m;
}

// ---- tab indentation (checkIndentation) -------------------------------------------------------------------

bool isBlank(char c) { return c == ' ' || c == '\t'; }

// What carries over from one line to the next: an unclosed quoted scalar or flow collection.
struct LineScan {
  char quote = 0; // '"' or '\'' while inside a quoted scalar
  int flow = 0;   // depth of open '[' / '{'
};

// Whether position i of `s` (a line without its indentation) can begin a node, so that a quote or a '|' there
// is an indicator rather than part of a plain scalar: the line start, after '[' '{' (or ',' in flow), after a
// ':' '-' '?' indicator and white space, after "---", or after a tag or anchor that itself begins a node.
bool beginsNode(const std::string& s, size_t i, bool inFlow) {
  size_t k = i;
  while (k > 0 && isBlank(s[k - 1])) --k;
  if (k == 0) return true;
  const bool spaced = k < i;
  const char c = s[k - 1];
  if (c == '[' || c == '{' || (c == ',' && inFlow)) return true;
  if (c == ':') return spaced || inFlow;
  if (!spaced) return false;
  if (c == '-' && k == 3 && s.compare(0, 3, "---") == 0) return true;
  if (c == '-' || c == '?') return k == 1 || isBlank(s[k - 2]);
  size_t t = k;
  while (t > 0 && !isBlank(s[t - 1])) --t;
  return (s[t] == '!' || s[t] == '&') && beginsNode(s, t, inFlow);
}

// Scan one line's content (without its indentation), updating the quote / flow state; returns the length of
// the content before a comment.
size_t scanLine(const std::string& s, LineScan& st) {
  for (size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (st.quote == '"') {
      if (c == '\\') ++i;
      else if (c == '"') st.quote = 0;
      continue;
    }
    if (st.quote == '\'') {
      if (c == '\'' && i + 1 < s.size() && s[i + 1] == '\'') ++i; // '' is an escaped quote
      else if (c == '\'') st.quote = 0;
      continue;
    }
    if (c == '#' && (i == 0 || isBlank(s[i - 1]))) return i;
    if ((c == '"' || c == '\'') && beginsNode(s, i, st.flow > 0)) st.quote = c;
    else if ((c == '[' || c == '{') && (st.flow > 0 || beginsNode(s, i, false))) ++st.flow;
    else if ((c == ']' || c == '}') && st.flow > 0) --st.flow;
  }
  return s.size();
}

// If the content `s` (comment already cut) ends in a block scalar header ("|", ">-", "|2", ...), its explicit
// indentation digit (0 when auto-detected) and the column of the header's node (after any tag/anchor);
// std::nullopt otherwise.
struct BlockHeader {
  int indent = 0;
  size_t node = 0;
};
std::optional<BlockHeader> blockHeader(const std::string& s) {
  size_t end = s.size();
  while (end > 0 && isBlank(s[end - 1])) --end;
  size_t t = end;
  while (t > 0 && !isBlank(s[t - 1])) --t;
  if (t == end || (s[t] != '|' && s[t] != '>') || end - t > 3) return std::nullopt;
  BlockHeader h;
  bool chomp = false;
  for (size_t i = t + 1; i < end; ++i) {
    const char c = s[i];
    if ((c == '+' || c == '-') && !chomp) chomp = true;
    else if (c >= '1' && c <= '9' && h.indent == 0) h.indent = c - '0';
    else return std::nullopt;
  }
  if (!beginsNode(s, t, false)) return std::nullopt;
  // Step back over tags and anchors that belong to the same node ("key: !!str |").
  h.node = t;
  for (;;) {
    size_t k = h.node;
    while (k > 0 && isBlank(s[k - 1])) --k;
    size_t b = k;
    while (b > 0 && !isBlank(s[b - 1])) --b;
    if (b == k || (s[b] != '!' && s[b] != '&')) break;
    h.node = b;
  }
  return h;
}

// The indentation n of the node that holds a block scalar whose header ends the line (content `s`, indented
// by `indent` columns): the key's column for "key: |", the last '-'/'?' for "- |", -1 for "--- |", and one
// less than the line's indentation for a header alone on its line (its parent is on an earlier line).
int blockParentIndent(const std::string& s, int indent, size_t headerNode) {
  if (s.compare(0, 3, "---") == 0 && (s.size() == 3 || isBlank(s[3]))) return -1;
  size_t p = 0;
  int lastIndicator = -1;
  while (p < s.size() && (s[p] == '-' || s[p] == '?' || s[p] == ':') && (p + 1 == s.size() || isBlank(s[p + 1]))) {
    lastIndicator = int(p);
    ++p;
    while (p < s.size() && isBlank(s[p])) ++p;
  }
  if (headerNode > p) return indent + int(p);
  return lastIndicator >= 0 ? indent + lastIndicator : indent - 1;
}

} // namespace

bool checkIndentation(const std::string& text, const std::string& file, Errors& errors) {
  const size_t before = errors.size();
  LineScan st;
  bool inBlock = false; // inside a block scalar's content
  int blockParent = 0;  // ... whose parent node is indented this much
  int blockIndent = -1; // ... and whose content is indented this much (-1: not yet seen)
  size_t pos = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0; // a UTF-8 byte order mark is no column
  for (int lineNo = 1; pos < text.size(); ++lineNo) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    size_t ws = 0;
    while (ws < line.size() && isBlank(line[ws])) ++ws;
    if (ws == line.size()) continue; // whitespace only: no indentation to speak of
    int spaces = 0;
    while (spaces < int(line.size()) && line[size_t(spaces)] == ' ') ++spaces;
    if (inBlock) {
      // Block scalar content keeps whatever follows its indentation, tabs included.
      if (blockIndent < 0 && spaces > blockParent) {
        blockIndent = spaces;
        continue;
      }
      if (blockIndent >= 0 && spaces >= blockIndent) continue;
      inBlock = false;
    }
    const bool continued = st.quote != 0 || st.flow > 0; // leading white space of a flow line is separation
    if (!continued && line[ws] != '#') {
      const size_t tab = line.find('\t');
      if (tab < ws)
        errors.emplace_back(ErrorLocation{file, lineNo, int(tab) + 1, {}}, "tab used for indentation",
                            "YAML forbids tabs; use spaces");
    }
    const std::string content = line.substr(ws);
    const std::string code = content.substr(0, scanLine(content, st));
    if (continued || st.quote != 0 || st.flow > 0) continue;
    if (const auto h = blockHeader(code)) {
      inBlock = true;
      blockParent = blockParentIndent(code, int(ws), h->node);
      blockIndent = h->indent > 0 ? blockParent + h->indent : -1;
    }
  }
  return errors.size() == before;
}

ErrorLocation locate(const YAML::Node& node, const std::string& file, const std::string& key) {
  ErrorLocation w;
  w.file = file;
  w.key = key;
  if (node.IsDefined()) {
    const YAML::Mark m = node.Mark();
    if (!m.is_null() && m.line >= 0) {
      w.line = m.line + 1;
      w.column = m.column + 1;
    }
  }
  return w;
}

std::optional<YAML::Node> loadYamlFile(const std::string& path, Errors& errors) {
  std::ifstream in(path);
  if (!in) {
    errors.emplace_back(ErrorLocation{path, 0, 0, {}}, "cannot read file");
    return std::nullopt;
  }
  std::stringstream text;
  text << in.rdbuf();
  if (!checkIndentation(text.str(), path, errors)) return std::nullopt;
  try {
    YAML::Node n = YAML::Load(text.str());
    if (n.IsNull() || !n.IsDefined()) n = YAML::Node(YAML::NodeType::Map);
    return n;
  } catch (const YAML::Exception& e) {
    ErrorLocation w{path, 0, 0, {}};
    if (!e.mark.is_null()) {
      w.line = e.mark.line + 1;
      w.column = e.mark.column + 1;
    }
    errors.emplace_back(w, "YAML syntax error: " + e.msg);
    return std::nullopt;
  }
}

YAML::Node numberNode(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return YAML::Node(std::string(buf, r.ptr));
}

bool parseBool(const YAML::Node& n, bool& out) {
  if (!n.IsDefined() || !n.IsScalar()) return false;
  return YAML::convert<bool>::decode(n, out);
}

bool parseInt(const YAML::Node& n, long long& out) {
  if (!n.IsDefined() || !n.IsScalar()) return false;
  const std::string& s = n.Scalar();
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (b != e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e && b != e;
}

bool parseDouble(const YAML::Node& n, double& out) {
  if (!n.IsDefined() || !n.IsScalar()) return false;
  const std::string& s = n.Scalar();
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (b != e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, out, std::chars_format::general);
  return r.ec == std::errc() && r.ptr == e && b != e && std::isfinite(out);
}

std::string describeNode(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "'" + n.Scalar() + "'";
}

// ---- Spec -------------------------------------------------------------------------------------------------

Spec Spec::boolean() { return Spec(Kind::Bool); }
Spec Spec::integer() { return Spec(Kind::Int); }
Spec Spec::number() { return Spec(Kind::Double); }
Spec Spec::string() { return Spec(Kind::String); }
Spec Spec::any() { return Spec(Kind::Any); }
Spec Spec::oneOf(std::vector<std::string> choices) {
  Spec s(Kind::Enum);
  s.choices_ = std::move(choices);
  return s;
}
Spec Spec::listOf(Spec element) {
  Spec s(Kind::List);
  s.element_ = std::make_shared<const Spec>(std::move(element));
  return s;
}
Spec Spec::mapping(Schema schema) {
  Spec s(Kind::Mapping);
  s.schema_ = std::make_shared<const Schema>(std::move(schema));
  return s;
}
Spec Spec::dictOf(Spec value) {
  Spec s(Kind::Dict);
  s.element_ = std::make_shared<const Spec>(std::move(value));
  return s;
}

Spec& Spec::greaterThan(double v) { min_ = v; minExclusive_ = true; return *this; }
Spec& Spec::atLeast(double v) { min_ = v; minExclusive_ = false; return *this; }
Spec& Spec::lessThan(double v) { max_ = v; maxExclusive_ = true; return *this; }
Spec& Spec::atMost(double v) { max_ = v; maxExclusive_ = false; return *this; }
Spec& Spec::length(int n) { length_ = n; return *this; }
Spec& Spec::check(Check c) { checks_.push_back(std::move(c)); return *this; }

std::string Spec::rangeText() const {
  std::string s;
  if (min_) s += std::string(minExclusive_ ? "> " : ">= ") + formatNumber(*min_);
  if (max_) s += std::string(s.empty() ? "" : " and ") + (maxExclusive_ ? "< " : "<= ") + formatNumber(*max_);
  return s;
}

std::string Spec::typeName() const {
  std::string r = rangeText().empty() ? "" : " " + rangeText();
  switch (kind_) {
  case Kind::Bool: return "a boolean (true/false)";
  case Kind::Int: return "an integer" + r;
  case Kind::Double: return "a number" + r;
  case Kind::String: return "a string";
  case Kind::Enum: return "one of: " + joinNames(choices_);
  case Kind::List: {
    return "a list" + (length_ >= 0 ? " of " + std::to_string(length_) + " entries" : std::string()) + ", each " +
           element_->typeName();
  }
  case Kind::Mapping: return "a mapping";
  case Kind::Dict: return "a mapping of names, each to " + element_->typeName();
  case Kind::Any: return "a value";
  }
  return "a value";
}

bool Spec::checkRange(double v, const ErrorLocation& where, Errors& errors) const {
  const bool lowOk = !min_ || (minExclusive_ ? v > *min_ : v >= *min_);
  const bool highOk = !max_ || (maxExclusive_ ? v < *max_ : v <= *max_);
  if (lowOk && highOk) return true;
  std::string m = "must be ";
  if (!lowOk) m += std::string(minExclusive_ ? "> " : ">= ") + formatNumber(*min_);
  else m += std::string(maxExclusive_ ? "< " : "<= ") + formatNumber(*max_);
  errors.emplace_back(where, m + ", got " + formatNumber(v));
  return false;
}

void Spec::validate(YAML::Node value, const std::string& file, const std::string& key, Errors& errors) const {
  const ErrorLocation where = locate(value, file, key);
  const size_t before = errors.size();
  auto expected = [&](const std::string& what) {
    errors.emplace_back(where, "expected " + what + ", got " + describeNode(value));
  };
  switch (kind_) {
  case Kind::Bool: {
    bool b;
    if (!parseBool(value, b)) expected("a boolean (true/false)");
    break;
  }
  case Kind::Int: {
    long long i;
    if (!parseInt(value, i)) expected("an integer");
    else checkRange(double(i), where, errors);
    break;
  }
  case Kind::Double: {
    double d;
    if (!parseDouble(value, d)) expected("a number");
    else checkRange(d, where, errors);
    break;
  }
  case Kind::String:
    if (!value.IsScalar()) expected("a string");
    break;
  case Kind::Enum:
    if (!value.IsScalar()) expected("one of: " + joinNames(choices_));
    else if (std::find(choices_.begin(), choices_.end(), value.Scalar()) == choices_.end())
      errors.emplace_back(where, unknownMessage("value", value.Scalar(), choices_), "valid: " + joinNames(choices_));
    break;
  case Kind::List:
    if (!value.IsSequence()) {
      expected("a list");
      break;
    }
    if (length_ >= 0 && int(value.size()) != length_) {
      errors.emplace_back(where, "expected " + std::to_string(length_) + " entries, got " +
                                     std::to_string(value.size()));
      break;
    }
    for (size_t i = 0; i < value.size(); ++i)
      element_->validate(value[i], file, key + "[" + std::to_string(i) + "]", errors);
    break;
  case Kind::Mapping:
    if (!value.IsMap()) {
      expected("a mapping");
      break;
    }
    schema_->validate(value, file, key, errors);
    break;
  case Kind::Dict: {
    if (!value.IsMap()) {
      expected("a mapping");
      break;
    }
    std::set<std::string> seen;
    for (auto it = value.begin(); it != value.end(); ++it) {
      const std::string name = it->first.Scalar();
      if (!it->first.IsScalar() || name.empty()) {
        errors.emplace_back(locate(it->first, file, key), "expected a name as key, got " + describeNode(it->first));
        continue;
      }
      if (!seen.insert(name).second) {
        errors.emplace_back(locate(it->first, file, childKey(key, name)), "duplicate key '" + name + "'");
        continue;
      }
      element_->validate(it->second, file, childKey(key, name), errors);
    }
    break;
  }
  case Kind::Any: break;
  }
  if (errors.size() == before)
    for (const auto& c : checks_) c(value, where, errors);
}

// ---- Schema -----------------------------------------------------------------------------------------------

Schema& Schema::required(std::string name, Spec spec, std::string description) {
  return add(SchemaKey{std::move(name), std::move(spec), true, std::nullopt, std::move(description)});
}
Schema& Schema::optional(std::string name, Spec spec, std::string description) {
  return add(SchemaKey{std::move(name), std::move(spec), false, std::nullopt, std::move(description)});
}
Schema& Schema::add(SchemaKey key) {
  SPH_CHECK(find(key.name) == nullptr, "duplicate schema key '" << key.name << "'");
  keys_.push_back(std::move(key));
  return *this;
}
const SchemaKey* Schema::find(const std::string& name) const {
  for (const auto& k : keys_)
    if (k.name == name) return &k;
  return nullptr;
}
std::vector<std::string> Schema::keyNames() const {
  std::vector<std::string> n;
  for (const auto& k : keys_) n.push_back(k.name);
  return n;
}

void Schema::validate(YAML::Node node, const std::string& file, const std::string& keyPath, Errors& errors) const {
  if (!node.IsDefined() || node.IsNull()) node = YAML::Node(YAML::NodeType::Map);
  if (!node.IsMap()) {
    errors.emplace_back(locate(node, file, keyPath), "expected a mapping, got " + describeNode(node));
    return;
  }
  std::set<std::string> seen;
  for (auto it = node.begin(); it != node.end(); ++it) {
    if (!it->first.IsScalar()) {
      errors.emplace_back(locate(it->first, file, keyPath), "expected a key name, got " + describeNode(it->first));
      continue;
    }
    const std::string name = it->first.Scalar();
    const std::string path = childKey(keyPath, name);
    if (!seen.insert(name).second) {
      errors.emplace_back(locate(it->first, file, path), "duplicate key '" + name + "'");
      continue;
    }
    const SchemaKey* k = find(name);
    if (!k) {
      errors.emplace_back(locate(it->first, file, path), unknownMessage("key", name, keyNames()),
                          "valid: " + joinNames(keyNames()));
      continue;
    }
    k->spec.validate(it->second, file, path, errors);
  }
  for (const auto& k : keys_) {
    if (seen.count(k.name)) continue;
    if (k.required) {
      errors.emplace_back(locate(node, file, childKey(keyPath, k.name)), "missing required key '" + k.name + "'",
                          "expected " + k.spec.typeName());
    } else if (k.defaultValue) {
      YAML::Node d = YAML::Clone(*k.defaultValue);
      if (k.spec.kind() == Spec::Kind::Mapping && (d.IsNull() || d.IsMap())) {
        if (d.IsNull()) d = YAML::Node(YAML::NodeType::Map);
        k.spec.schema()->validate(d, file, childKey(keyPath, k.name), errors); // fill nested defaults
      }
      node[k.name] = d;
    }
  }
}

void Schema::describe(std::ostream& os, int indent) const {
  const std::string pad(size_t(std::max(indent, 0)), ' ');
  for (const auto& k : keys_) {
    os << pad << k.name << ": " << k.spec.typeName();
    if (k.required) os << ", required";
    else if (k.defaultValue) {
      YAML::Emitter e;
      e << YAML::Flow << *k.defaultValue;
      os << ", default " << e.c_str();
    } else os << ", optional";
    if (!k.description.empty()) os << " -- " << k.description;
    os << '\n';
    const Spec* s = &k.spec;
    while (s->kind() == Spec::Kind::List || s->kind() == Spec::Kind::Dict) s = s->element();
    if (s->kind() == Spec::Kind::Mapping) s->schema()->describe(os, indent + 2);
  }
}

} // namespace sph::yaml
