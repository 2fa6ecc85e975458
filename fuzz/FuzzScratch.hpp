// FuzzScratch: a private scratch directory for one fuzz process (under $TMPDIR, /dev/shm when it exists), and
// writing a fuzz input into a file there. The loaders read files, so every input reaches them as a file.
#pragma once
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace sph::fuzz {

inline const std::filesystem::path& scratchDirectory() {
  static const std::filesystem::path dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string base = tmp && *tmp ? tmp : (std::filesystem::is_directory("/dev/shm") ? "/dev/shm" : "/tmp");
    std::string pattern = base + "/sphfuzz.XXXXXX";
    if (!mkdtemp(pattern.data())) throw std::runtime_error("cannot create a scratch directory in " + base);
    return std::filesystem::path(pattern);
  }();
  return dir;
}

inline void writeFile(const std::filesystem::path& path, const void* data, size_t size) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(static_cast<const char*>(data), std::streamsize(size));
  if (!f.flush()) throw std::runtime_error("cannot write " + path.string());
}

inline void writeFile(const std::filesystem::path& path, const std::string& text) { writeFile(path, text.data(), text.size()); }

} // namespace sph::fuzz
