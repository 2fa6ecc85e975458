// PluginLoader: finds and dlopen()s operator plugins (RTLD_NOW) and lets them register their models.
//
// Search path, in order: $SPH_PLUGIN_PATH (colon separated), <exe dir>/../lib/sph/plugins (works in the build
// tree and in an install prefix). A plugin file is named sphplugin_<ID>.so. Any failure — not found, dlopen
// error, missing entry point, ABI mismatch — throws a UserError naming the path and the reason. A refused
// library is remembered: loadAll skips it (it was reported once), loads the rest and only then rethrows the
// first new refusal, so one broken file on the path does not hide every other plugin. Libraries are never
// closed during a run.
#pragma once
#include "sph/plugin/Registry.hpp"

#include <string>
#include <vector>

namespace sph {

class PluginLoader {
public:
  explicit PluginLoader(Registry& r = Registry::global()) : registry_(r) {}

  static std::vector<std::string> searchPath();
  // Plugin IDs (sphplugin_<ID>.so) on the search path, sorted, for "not found" hints.
  static std::vector<std::string> availableIds();
  // Load one plugin, given as a path (contains '/' or ends in .so) or as a plugin ID looked up on the path.
  void load(const std::string& pathOrId);
  // Load every sphplugin_*.so found on the search path (skipping ones already loaded or refused); throws the
  // first new refusal after loading all the others.
  void loadAll();
  // Make sure a model is registered: try sphplugin_<name>.so, then everything on the path.
  void ensureModel(const std::string& modelName);

  const std::vector<std::string>& loaded() const { return loaded_; }
  const std::vector<std::string>& refused() const { return refused_; }

private:
  void open(const std::string& path, const std::string& canonical);
  Registry& registry_;
  std::vector<std::string> loaded_, refused_; // canonical paths
};

// The directory of the running executable (from /proc/self/exe).
std::string executableDirectory();

} // namespace sph
