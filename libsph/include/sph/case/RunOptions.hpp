// RunOptions: how an application (operators pipeline, ISPH case) is run, as chosen on the sphRun command line.
#pragma once
#include <iostream>
#include <ostream>

namespace sph {

struct RunOptions {
  int threads = 0;              // OpenMP threads; 0 = controlDict.threads (0 there = all hardware threads)
  bool progress = true;         // progress lines (sphRun --no-progress or controlDict.progress: false turn them off)
  std::ostream* log = &std::cout; // where the run log goes
  bool restart = false;         // continue from the newest intact checkpoint (sphRun --restart)
  bool forceRestart = false;    // ... even when the configuration or plugin set changed (--force-restart)
};

} // namespace sph
