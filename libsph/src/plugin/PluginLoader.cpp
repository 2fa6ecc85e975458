// Plugin loading with dlopen(RTLD_NOW) (see sph/plugin/PluginLoader.hpp).
#include "sph/plugin/PluginLoader.hpp"
#include "sph/plugin/PluginApi.hpp"

#include <algorithm>
#include <set>
#include <cstdlib>
#include <dlfcn.h>
#include <filesystem>
#include <optional>
#include <unistd.h>

namespace fs = std::filesystem;

namespace sph {

std::string executableDirectory() {
  std::error_code ec;
  auto p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : p.parent_path().string();
}

std::vector<std::string> PluginLoader::searchPath() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("SPH_PLUGIN_PATH")) {
    std::string s(env);
    size_t start = 0;
    while (start <= s.size()) {
      size_t e = s.find(':', start);
      if (e == std::string::npos) e = s.size();
      if (e > start) dirs.push_back(s.substr(start, e - start));
      start = e + 1;
    }
  }
  dirs.push_back((fs::path(executableDirectory()) / ".." / "lib" / "sph" / "plugins").lexically_normal().string());
  return dirs;
}

std::vector<std::string> PluginLoader::availableIds() {
  std::set<std::string> ids;
  for (const auto& d : searchPath()) {
    std::error_code ec;
    if (!fs::is_directory(d, ec)) continue;
    for (const auto& f : fs::directory_iterator(d, ec)) {
      const std::string n = f.path().filename().string();
      if (n.starts_with("sphplugin_") && n.ends_with(".so")) ids.insert(n.substr(10, n.size() - 13));
    }
  }
  return {ids.begin(), ids.end()};
}

void PluginLoader::load(const std::string& pathOrId) {
  std::string path = pathOrId;
  const bool isPath = pathOrId.find('/') != std::string::npos || pathOrId.ends_with(".so");
  if (!isPath) {
    path.clear();
    std::string tried;
    for (const auto& d : searchPath()) {
      fs::path p = fs::path(d) / ("sphplugin_" + pathOrId + ".so");
      tried += (tried.empty() ? "" : ", ") + p.string();
      if (fs::exists(p)) { path = p.string(); break; }
    }
    if (path.empty()) throw UserError("plugin '" + pathOrId + "' not found", "looked for " + tried);
  }
  std::error_code ec;
  const std::string canonical = fs::weakly_canonical(path, ec).string();
  if (std::find(loaded_.begin(), loaded_.end(), canonical) != loaded_.end()) return;
  if (!fs::exists(path)) throw UserError("plugin library '" + path + "' not found");
  try {
    open(path, canonical);
  } catch (...) {
    if (std::find(refused_.begin(), refused_.end(), canonical) == refused_.end()) refused_.push_back(canonical);
    throw;
  }
}

void PluginLoader::open(const std::string& path, const std::string& canonical) {
  void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) throw UserError("cannot load plugin '" + path + "': " + dlerror());
  using Fn = const PluginDescriptor* (*)();
  auto fn = reinterpret_cast<Fn>(dlsym(h, "sph_plugin_descriptor"));
  if (!fn) throw UserError("'" + path + "' is not a libsph plugin: no sph_plugin_descriptor entry point");
  const PluginDescriptor* d = fn();
  if (!d || d->abiVersion != kPluginAbiVersion)
    throw UserError("plugin '" + path + "' has plugin ABI " + std::to_string(d ? d->abiVersion : -1) +
                        ", this libsph expects " + std::to_string(kPluginAbiVersion),
                    std::string("rebuild it against libsph ") + SPH_VERSION_STRING);
  const std::string prev = registry_.currentLibrary;
  registry_.currentLibrary = canonical;
  try {
    d->registerAll(registry_);
  } catch (...) {
    registry_.currentLibrary = prev;
    throw;
  }
  registry_.currentLibrary = prev;
  loaded_.push_back(canonical);
}

void PluginLoader::loadAll() {
  std::optional<UserError> firstRefusal;
  for (const auto& d : searchPath()) {
    std::error_code ec;
    if (!fs::is_directory(d, ec)) continue;
    std::vector<std::string> files;
    for (const auto& f : fs::directory_iterator(d, ec)) {
      const auto n = f.path().filename().string();
      if (n.starts_with("sphplugin_") && n.ends_with(".so")) files.push_back(f.path().string());
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      std::error_code ec2;
      const std::string canonical = fs::weakly_canonical(f, ec2).string();
      if (std::find(loaded_.begin(), loaded_.end(), canonical) != loaded_.end() ||
          std::find(refused_.begin(), refused_.end(), canonical) != refused_.end())
        continue;
      try {
        load(f);
      } catch (const UserError& e) {
        if (!firstRefusal) firstRefusal = e;
      }
    }
  }
  if (firstRefusal) throw *firstRefusal;
}

void PluginLoader::ensureModel(const std::string& name) {
  if (registry_.contains(name)) return;
  for (const auto& d : searchPath()) {
    fs::path p = fs::path(d) / ("sphplugin_" + name + ".so");
    if (fs::exists(p)) {
      load(p.string());
      if (registry_.contains(name)) return;
    }
  }
  loadAll();
}

} // namespace sph
