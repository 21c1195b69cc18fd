// The progress line: for each job in flight its variant, seed, phase, world, run i/N,
// simulated time and latest training loss; then the simulated time of the whole experiment,
// the measured simulated/wall ratio (start-up of the processes included) and an ETA from it.
// Redrawn in place on a terminal; a plain line every ~10 s otherwise (a log file gets no
// carriage returns). Thread-safe: each side-by-side job (--jobs) reports on its own lane.
#pragma once

#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>
#include <vector>

#include "tools/experiment/monitor.hpp"
#include "tools/experiment/protocol.hpp"

namespace bcnav::tools::experiment {

class Progress {
 public:
  Progress(double total_sim_s, int total_runs, int lanes = 1, std::FILE* out = stdout);

  void start_run(int lane, const PlannedRun& run, int index);  // index in the plan, from 0
  void update(int lane, const MonitorSnapshot& s);
  // The lane's run ended: done, its simulated seconds count as done; otherwise they do not.
  void end_run(int lane, bool done);
  // Clears the redrawn line and prints `text` (stderr), so messages and the line don't mix.
  void message(const std::string& text);
  // Clears the redrawn line before other output.
  void clear();

  double sim_done_s() const;
  double wall_s() const;

 private:
  struct Lane {
    bool active = false;
    std::string label;
    double run_sim_s = 0, run_duration_s = 0;
    float loss = 0;
    bool have_loss = false;
    std::uint32_t interventions = 0;
  };
  void draw(bool force);  // under mutex_
  void clear_locked();

  mutable std::mutex mutex_;
  std::FILE* out_;
  bool tty_;
  double total_sim_s_;
  int total_runs_;
  double done_sim_s_ = 0;
  std::vector<Lane> lanes_;
  std::chrono::steady_clock::time_point t0_, last_draw_;
  bool drawn_ = false;
};

}  // namespace bcnav::tools::experiment
