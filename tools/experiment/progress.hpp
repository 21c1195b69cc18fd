// The progress line: variant, seed, phase, world, run i/N, simulated time of the run and of
// the whole experiment, the latest training loss and an ETA from the measured simulated/wall
// ratio (start-up of the processes included). Redrawn in place on a terminal; a plain line
// every ~10 s otherwise (a log file gets no carriage returns).
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

#include "experiment/monitor.hpp"
#include "experiment/protocol.hpp"

namespace bcnav::tools::experiment {

class Progress {
 public:
  Progress(double total_sim_s, int total_runs, std::FILE* out = stdout);

  void start_run(const PlannedRun& run, int index);  // index from 0
  void update(const MonitorSnapshot& s);
  // The run ended: its simulated seconds count as done.
  void end_run(double sim_s);
  // Clears the redrawn line before other output.
  void clear();

  double sim_done_s() const { return done_sim_s_; }
  double wall_s() const;

 private:
  void draw(bool force);

  std::FILE* out_;
  bool tty_;
  double total_sim_s_;
  int total_runs_;
  double done_sim_s_ = 0;
  double run_sim_s_ = 0;
  float loss_ = 0;
  bool have_loss_ = false;
  std::uint32_t interventions_ = 0;
  std::string label_;
  double run_duration_s_ = 0;
  std::chrono::steady_clock::time_point t0_, last_draw_;
  bool drawn_ = false;
};

}  // namespace bcnav::tools::experiment
