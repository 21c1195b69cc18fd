// The experiment's own eyes on its domain: the simulation's ticks (bcnav/clock), the
// controller's answers (bcnav/drive) and its status (bcnav/status: training loss,
// interventions). Used for the progress line and to tell which process hangs in lockstep:
// a tick left unanswered is the controller's, an answered tick with no next one the
// simulation's. It never reads camera or scan (big samples, and it is not a sensor reader).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

namespace bcnav::tools::experiment {

struct MonitorSnapshot {
  bool any_tick = false;         // since reset()
  std::uint64_t last_tick = 0;   // newest SimTick
  std::int64_t sim_time_ns = 0;  // its stamp
  bool any_answer = false;
  std::uint64_t last_answered = 0;                      // newest DriveCommand.answers_tick
  std::chrono::steady_clock::time_point last_progress;  // wall time of the newest tick
  bool any_status = false;
  float train_loss = 0;
  std::uint64_t train_steps = 0;
  std::uint32_t interventions = 0;
};

class Monitor {
 public:
  // With `secure_dir` (DDS-Security), it authenticates as the read-only "inspector" identity.
  explicit Monitor(int domain, const std::string& secure_dir = "");
  ~Monitor();
  Monitor(const Monitor&) = delete;
  Monitor& operator=(const Monitor&) = delete;

  // A new run starts: forget the previous run's ticks.
  void reset();
  MonitorSnapshot snapshot() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bcnav::tools::experiment
