// The plan carried out on one or more jobs side by side (--jobs): each job is a thread with a
// DDS domain and a monitor of its own, taking the next run whose dependency is done (a
// training chain runs in order; test episodes and baselines are independent of each other),
// the one with the longest chain of runs waiting for it first.
// A lockstep run keeps about one core busy - the simulation and the controller take turns -
// so on a 2-core machine two jobs nearly double the throughput.
//
// After every run its manifest entry is updated and experiment.json rewritten. The first run
// that fails stops the runs in flight on the other jobs (marked interrupted, "another job's
// run failed"); Ctrl-C stops them all.
#pragma once

#include <string>
#include <vector>

#include "tools/analysis/manifest.hpp"
#include "tools/experiment/progress.hpp"
#include "tools/experiment/protocol.hpp"
#include "tools/experiment/run_executor.hpp"

namespace bcnav::tools::experiment {

// Runs `runs` (m.runs[i] is runs[i]'s entry) on one job per domain in `domains`. Returns the
// exit code: 0 all done, 1 a run failed, 130 interrupted.
int run_plan(const std::vector<PlannedRun>& runs, analysis::Manifest& m,
             const std::string& manifest_path, const ExecutorOptions& options,
             const std::vector<int>& domains, Progress& progress);

}  // namespace bcnav::tools::experiment
