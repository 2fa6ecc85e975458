// StopRequest: a running case is asked to stop cleanly by SIGTERM, SIGINT or a file named `stop` in its
// directory.
//
// installStopSignalHandlers() (called once by the application) makes SIGTERM and SIGINT only set a
// sig_atomic_t flag; the run polls stopReason() at every step boundary, writes a checkpoint and its final
// output, and exits 0. A second SIGINT/SIGTERM while stopping restores the default action, so pressing Ctrl-C
// twice still ends a run at once. The `stop` file is removed when the stop is honoured (else a restart would
// stop again at once).
#pragma once
#include <string>

namespace sph {

void installStopSignalHandlers();

// Empty when no stop was requested; else what asked: "SIGTERM", "SIGINT" or "stop file".
std::string stopReason(const std::string& caseDir);

// Path of the stop file of a case: <caseDir>/stop.
std::string stopFilePath(const std::string& caseDir);

} // namespace sph
