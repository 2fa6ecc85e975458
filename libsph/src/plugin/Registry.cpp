// Registry implementation (see sph/plugin/Registry.hpp).
#include "sph/plugin/Registry.hpp"
#include "sph/core/Names.hpp"

#include <algorithm>
#include <sstream>

namespace sph {

Registry& Registry::global() {
  static Registry r;
  return r;
}

void Registry::add(ModelEntry e) {
  if (e.info.name.empty()) throw InternalError("model registered without a name");
  if (contains(e.info.name))
    throw UserError("duplicate model name '" + e.info.name + "' (from " + currentLibrary + ", already from " +
                    find(e.info.name).library + ")");
  e.library = currentLibrary;
  entries_.push_back(std::move(e));
}

bool Registry::contains(const std::string& name) const {
  return std::any_of(entries_.begin(), entries_.end(), [&](const auto& e) { return e.info.name == name; });
}

const ModelEntry& Registry::find(const std::string& name) const {
  for (const auto& e : entries_)
    if (e.info.name == name) return e;
  std::string all;
  for (const auto& e : entries_) all += (all.empty() ? "" : ", ") + e.info.name;
  throw UserError("unknown model '" + name + "'", "valid: " + all);
}

const ModelEntry& Registry::find(const std::string& name, OperatorKind kind) const {
  for (const auto& e : entries_)
    if (e.info.name == name && e.info.kind == kind) return e;
  std::vector<std::string> names;
  for (auto* e : list(kind)) names.push_back(e->info.name);
  const std::string near = closestMatch(name, names);
  throw UserError(std::string("unknown ") + toString(kind) + " '" + name + "'" + (near.empty() ? "" : ", did you mean '" + near + "'?"),
                  "valid: " + validNames(kind));
}

std::vector<const ModelEntry*> Registry::list() const {
  std::vector<const ModelEntry*> v;
  for (const auto& e : entries_) v.push_back(&e);
  std::sort(v.begin(), v.end(), [](auto a, auto b) {
    return std::make_pair(int(a->info.kind), a->info.name) < std::make_pair(int(b->info.kind), b->info.name);
  });
  return v;
}

std::vector<const ModelEntry*> Registry::list(OperatorKind kind) const {
  std::vector<const ModelEntry*> v;
  for (auto* e : list())
    if (e->info.kind == kind) v.push_back(e);
  return v;
}

std::string Registry::validNames(OperatorKind kind) const {
  std::string s;
  for (auto* e : list(kind)) s += (s.empty() ? "" : ", ") + e->info.name;
  return s.empty() ? "(none registered)" : s;
}

ParameterSet Registry::resolve(const ModelEntry& e, const ParameterSet& given) {
  ParameterSet p;
  for (const auto& d : e.info.parameters) p[d.name] = d.defaultValue;
  for (const auto& [k, v] : given) {
    const std::string& name = k; // clang 14 cannot capture a structured binding
    auto it = std::find_if(e.info.parameters.begin(), e.info.parameters.end(), [&](auto& d) { return d.name == name; });
    if (it == e.info.parameters.end()) {
      std::string valid;
      for (const auto& d : e.info.parameters) valid += (valid.empty() ? "" : ", ") + d.name;
      throw UserError("model '" + e.info.name + "' has no parameter '" + k + "'",
                      "valid: " + (valid.empty() ? std::string("(none)") : valid));
    }
    if (!(v >= it->min && v <= it->max)) {
      std::ostringstream s;
      s << "parameter '" << k << "' of model '" << e.info.name << "' = " << v << " is out of range";
      std::ostringstream h;
      h << "valid: " << it->min << " .. " << it->max;
      throw UserError(s.str(), h.str());
    }
    p[k] = v;
  }
  return p;
}

std::vector<std::string> componentNames(OperatorKind kind, int dim) {
  switch (kind) {
  case OperatorKind::Interpolation: return {"value"};
  case OperatorKind::Gradient: return dim == 2 ? std::vector<std::string>{"x", "y"} : std::vector<std::string>{"x", "y", "z"};
  case OperatorKind::Laplacian: return {"laplacian"};
  case OperatorKind::Hessian:
    return dim == 2 ? std::vector<std::string>{"dxx", "dyy", "dxy"}
                    : std::vector<std::string>{"dxx", "dyy", "dzz", "dxy", "dyz", "dzx"};
  }
  return {};
}

} // namespace sph
