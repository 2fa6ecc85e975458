// Canonical configuration and plugin set of a run (see sph/case/RunIdentity.hpp).
#include "sph/case/RunIdentity.hpp"
#include "sph/formats/Checkpoint.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

namespace sph {

namespace {
// Keys that only decide where a run stops or what it saves.
const std::set<std::string> kRestartNeutralKeys{"controlDict.endTime", "controlDict.threads", "controlDict.progress",
                                                "controlDict.checkpoint"};

void flatten(const YAML::Node& n, const std::string& path, std::ostringstream& out) {
  if (kRestartNeutralKeys.count(path)) return;
  if (n.IsMap()) {
    for (const auto& kv : n) flatten(kv.second, path.empty() ? kv.first.Scalar() : path + "." + kv.first.Scalar(), out);
  } else if (n.IsSequence()) {
    if (n.size() == 0) out << path << ": []\n";
    for (size_t i = 0; i < n.size(); ++i) flatten(n[i], path + "[" + std::to_string(i) + "]", out);
  } else if (n.IsScalar()) {
    out << path << ": " << n.Scalar() << "\n";
  } else {
    out << path << ": ~\n";
  }
}

// "key: value" line -> (key, value)
std::pair<std::string, std::string> splitLine(const std::string& line) {
  const auto k = line.find(": ");
  return k == std::string::npos ? std::pair{line, std::string()} : std::pair{line.substr(0, k), line.substr(k + 2)};
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream s(text);
  for (std::string l; std::getline(s, l);) v.push_back(l);
  return v;
}
} // namespace

std::uint32_t RunIdentity::configurationHash() const { return crc32Of(configuration); }

std::string canonicalConfiguration(const std::string& resolvedYaml) {
  std::ostringstream out;
  flatten(YAML::Load(resolvedYaml), "", out);
  return out.str();
}

RunIdentity runIdentity(const Case& c, const Registry& registry, const std::vector<std::string>& models) {
  RunIdentity id;
  id.configuration = canonicalConfiguration(c.resolvedConfig);
  std::set<std::string> p;
  for (const auto& m : models)
    if (!m.empty()) p.insert(m + "=" + std::filesystem::path(registry.find(m).library).filename().string());
  id.plugins.assign(p.begin(), p.end());
  return id;
}

std::string identityMismatch(const RunIdentity& then, const RunIdentity& now) {
  if (then.configuration != now.configuration) {
    // Compared key by key: the same keys with the same values in another order (a block's keys reordered in a
    // file) are the same configuration. Reported: the first key, in the new order, whose value changed or that is
    // new; else the first that is gone.
    const auto a = lines(then.configuration), b = lines(now.configuration);
    std::map<std::string, std::string> va, vb;
    for (const auto& l : a) va.insert(splitLine(l));
    for (const auto& l : b) vb.insert(splitLine(l));
    auto value = [](const std::map<std::string, std::string>& m, const std::string& k) {
      const auto it = m.find(k);
      return it == m.end() ? std::string("absent") : it->second;
    };
    auto changed = [&](const std::string& key) {
      return "the configuration changed: " + key + " was " + value(va, key) + ", is now " + value(vb, key);
    };
    for (const auto& l : b) {
      const auto [key, v] = splitLine(l);
      if (value(va, key) != v) return changed(key);
    }
    for (const auto& l : a) {
      const std::string key = splitLine(l).first;
      if (!vb.count(key)) return changed(key);
    }
  }
  if (then.plugins != now.plugins) {
    std::vector<std::string> gone, added;
    std::set_difference(then.plugins.begin(), then.plugins.end(), now.plugins.begin(), now.plugins.end(), std::back_inserter(gone));
    std::set_difference(now.plugins.begin(), now.plugins.end(), then.plugins.begin(), then.plugins.end(), std::back_inserter(added));
    std::string m = "the plugin set changed:";
    if (!gone.empty()) m += " was " + gone.front();
    if (!added.empty()) m += std::string(gone.empty() ? "" : ",") + " is now " + added.front();
    return m;
  }
  return {};
}

} // namespace sph
