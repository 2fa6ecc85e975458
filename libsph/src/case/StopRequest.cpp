// Stop requests by signal or stop file (see sph/case/StopRequest.hpp).
#include "sph/case/StopRequest.hpp"

#include <csignal>
#include <signal.h>
#include <filesystem>

namespace sph {

namespace {
volatile std::sig_atomic_t gStopSignal = 0;

extern "C" void onStopSignal(int sig) {
  gStopSignal = sig;
  // The second signal of this kind takes the default action (terminate).
  std::signal(sig, SIG_DFL);
}
} // namespace

void installStopSignalHandlers() {
  struct sigaction sa {};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
}

std::string stopFilePath(const std::string& caseDir) { return (std::filesystem::path(caseDir) / "stop").string(); }

std::string stopReason(const std::string& caseDir) {
  const int sig = gStopSignal;
  if (sig == SIGTERM) return "SIGTERM";
  if (sig == SIGINT) return "SIGINT";
  std::error_code ec;
  if (std::filesystem::exists(stopFilePath(caseDir), ec)) return "stop file";
  return {};
}

} // namespace sph
