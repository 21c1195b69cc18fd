// One run: the recorder, the controller, the simulation - started in the order that makes the
// recording complete from tick 0 - then watched until all have exited, a child failed or hung,
// or the user asked to stop. Whatever happens, no child outlives execute_run().
#pragma once

#include <chrono>
#include <functional>
#include <string>

#include "experiment/monitor.hpp"
#include "experiment/protocol.hpp"

namespace bcnav::tools::experiment {

struct ExecutorOptions {
  std::string bin_dir;  // where bcnav-sim, bcnav-controller, bcnav-record are
  std::string out_dir;  // the experiment folder (children run there: paths are relative)
  // Lockstep makes progress every few milliseconds; this long without a new tick is a hang.
  std::chrono::seconds hang_after{30};
  // Before the first tick the simulation may wait for its peers (--peer-wait 60).
  std::chrono::seconds first_tick_within{90};
  std::chrono::seconds recorder_ready_within{30};
  std::chrono::seconds recorder_stop_within{10};
  std::chrono::seconds stop_grace{5};
};

enum class RunOutcome { kDone, kFailed, kInterrupted };

struct RunResult {
  RunOutcome outcome = RunOutcome::kDone;
  std::string error;   // one line: which process (and pid), what happened
  std::string detail;  // the last lines of that process's log
  double wall_s = 0;
};

// Called about every 100 ms while the run goes, for the progress line.
using RunTicker = std::function<void(const MonitorSnapshot&)>;

RunResult execute_run(const PlannedRun& run, const ExecutorOptions& o, Monitor& monitor,
                      const RunTicker& ticker);

}  // namespace bcnav::tools::experiment
