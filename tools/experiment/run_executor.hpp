// One run: the recorder, the controller, the simulation - started in the order that makes the
// recording complete from tick 0 - then watched until all have exited, a child failed or hung,
// or the user asked to stop; started once more when its processes never connected. Whatever
// happens, no child outlives execute_run().
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "hal/common/stop_signal.hpp"
#include "tools/experiment/monitor.hpp"
#include "tools/experiment/protocol.hpp"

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
  // A run whose processes never connected (the recorder matched no writer of the controller,
  // or the simulation sent no tick) is started again with fresh processes, up to this many
  // attempts in all: on a loaded machine a secure handshake is now and then never completed
  // (docs/reliability.md). A failure after the first tick is never retried.
  int startup_attempts = 2;
  int domain = -1;  // >= 0: the run's processes go on this domain (one per side-by-side job)
  std::string secure_dir{};  // DDS-Security folder of the runs: the monitor reads as "inspector"
  // Set when another job's run failed: this run stops its children like on Ctrl-C.
  const std::atomic<bool>* abort = nullptr;

  bool stopping() const { return hal::stop_requested() || (abort != nullptr && abort->load()); }
};

enum class RunOutcome { kDone, kFailed, kInterrupted };

struct RunResult {
  RunOutcome outcome = RunOutcome::kDone;
  std::string error;                          // one line: which process (and pid), what happened
  std::string detail;                         // the last lines of that process's log
  bool never_connected = false;               // failed before the first tick: may be started again
  std::vector<std::string> startup_failures;  // errors of earlier attempts, oldest first
  double wall_s = 0;                          // of every attempt
};

// Called about every 100 ms while the run goes, for the progress line.
using RunTicker = std::function<void(const MonitorSnapshot&)>;

// `monitor` must be on the run's domain (o.domain when set).
RunResult execute_run(const PlannedRun& planned, const ExecutorOptions& o, Monitor& monitor,
                      const RunTicker& ticker);

}  // namespace bcnav::tools::experiment
