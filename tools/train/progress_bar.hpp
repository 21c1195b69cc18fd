// The progress line bcnav-train keeps on stderr while it trains: epoch, update, the running
// loss of the epoch and the time left, redrawn in place (at most 5 times a second) on a
// terminal. It writes nothing when stderr is not a terminal or it is turned off, so logs and
// pipes get only the per-epoch lines on stdout.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace bcnav::tools::train {

class ProgressBar {
 public:
  // `enabled` false: silent. `updates_per_epoch` and `epochs` give the whole run for the ETA.
  ProgressBar(std::FILE* out, bool enabled, int epochs, int updates_per_epoch);

  // After update `update` (from 0) of epoch `epoch` (from 1).
  void update(int epoch, int update, double running_loss);
  // Clears the line (before an epoch's result is printed on stdout).
  void clear();

  // The line itself, for tests: "epoch 2/10 [#####.....] 120/240 loss 0.0412 ETA 1m05s".
  static std::string line(int epoch, int epochs, int update, int updates, double running_loss,
                          double eta_s, int width = 24);

 private:
  std::FILE* out_;
  bool enabled_;
  int epochs_;
  int updates_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_{};
  bool drawn_ = false;
};

// 65 -> "1m05s", 3725 -> "1h02m", 7 -> "7s"; "?" for a negative or non-finite time.
std::string format_duration(double seconds);

}  // namespace bcnav::tools::train
