// Running the built sphRun from a test: scratch directories under <build>/test-tmp/<suite>/, case copies,
// file reading, and sphRun runs (blocking, or started in the background to be signalled) with their exit code,
// stdout and stderr. The plugin search path is the build tree's only (SPH_PLUGIN_PATH unset).
#pragma once
#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace sph::test {

namespace fs = std::filesystem;

inline const fs::path kSource = SPH_SOURCE_DIR;
inline const fs::path kBin = SPH_BINARY_DIR;
inline const fs::path kSphRun = kBin / "bin" / "sphRun";

// An empty directory <build>/test-tmp/<suite>/<name>.
inline fs::path freshDir(const std::string& suite, const std::string& name) {
  const fs::path d = kBin / "test-tmp" / suite / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

inline std::string readText(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

inline void writeText(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
}

inline bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

struct RunResult {
  int exitCode = -1; // -1: killed by a signal
  std::string out, err;
};

// A background sphRun: start() returns at once; finish() waits and collects the output.
class SphRunProcess {
public:
  // pluginPath, when given, becomes SPH_PLUGIN_PATH; otherwise the variable is unset. launcher, when given, starts
  // sphRun (e.g. "mpirun -np 2").
  explicit SphRunProcess(std::string args, std::string pluginPath = "", std::string launcher = "")
      : args_(std::move(args)), pluginPath_(std::move(pluginPath)), launcher_(std::move(launcher)) {}
  void start() {
    static int counter = 0;
    const fs::path dir = kBin / "test-tmp" / "sphRunOutput";
    fs::create_directories(dir);
    const std::string tag = std::to_string(::getpid()) + "_" + std::to_string(counter++);
    out_ = dir / ("stdout_" + tag);
    err_ = dir / ("stderr_" + tag);
    pid_ = ::fork();
    if (pid_ == 0) {
      if (pluginPath_.empty()) ::unsetenv("SPH_PLUGIN_PATH");
      else ::setenv("SPH_PLUGIN_PATH", pluginPath_.c_str(), 1);
      const std::string cmd = "exec " + launcher_ + " '" + kSphRun.string() + "' " + args_ + " >'" + out_.string() + "' 2>'" + err_.string() + "'";
      ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
  }
  void signal(int sig) const { ::kill(pid_, sig); }
  bool running() {
    if (exited_) return false;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      exited_ = true;
      status_ = status;
    }
    return !exited_;
  }
  RunResult finish() {
    int status = status_;
    if (!exited_) ::waitpid(pid_, &status, 0);
    exited_ = true;
    RunResult r;
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = readText(out_);
    r.err = readText(err_);
    fs::remove(out_);
    fs::remove(err_);
    return r;
  }

private:
  std::string args_, pluginPath_, launcher_;
  fs::path out_, err_;
  pid_t pid_ = -1;
  bool exited_ = false;
  int status_ = 0;
};

// Run sphRun with `args` (already quoted as needed) to completion.
inline RunResult sphRun(const std::string& args, const std::string& pluginPath = "") {
  SphRunProcess p(args, pluginPath);
  p.start();
  return p.finish();
}

} // namespace sph::test
