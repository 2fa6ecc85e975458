// caseCopy(name, dest, overrides): copy cases/<name>/{system,constant} to the build tree (dropping any generated
// output) and replace top-level "key:" lines of chosen files, for tests that run a shipped case with changes.
#pragma once
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace sph::test {

// overrides: file (relative to the case, e.g. "system/controlDict.yaml") -> {key -> replacement line}
using CaseOverrides = std::map<std::string, std::map<std::string, std::string>>;

inline std::filesystem::path caseCopy(const std::string& name, const std::string& dest, const CaseOverrides& overrides = {}) {
  namespace fs = std::filesystem;
  const fs::path src = fs::path(SPH_SOURCE_DIR) / "cases" / name, dst = fs::path(SPH_BINARY_DIR) / dest;
  fs::remove_all(dst);
  fs::create_directories(dst);
  for (const char* sub : {"system", "constant"}) fs::copy(src / sub, dst / sub, fs::copy_options::recursive);
  for (const auto& [file, keys] : overrides) {
    std::ifstream in(dst / file);
    std::stringstream out;
    for (std::string l; std::getline(in, l);) {
      std::string line = l;
      for (const auto& [key, replacement] : keys)
        if (l.rfind(key + ":", 0) == 0) line = replacement;
      out << line << "\n";
    }
    in.close();
    std::ofstream(dst / file) << out.str();
  }
  return dst;
}

} // namespace sph::test
