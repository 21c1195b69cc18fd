// The fixed-rate scheduler of the control loop, with absolute deadlines: tick n is due at
// start + n * period, whatever happened before, so the rate never drifts.
//
//   loop.start(clock.now_ns() + period);
//   for (;;) {
//     const hal::Wake w = loop.wait();
//     if (w == hal::Wake::kStopped) break;
//     if (w == hal::Wake::kTimedOut) continue;  // lockstep: same deadline again
//     loop.begin_stage(kSense); ...; loop.end_stage(kSense);
//     loop.finish();
//   }
//
// Scheduling reads clock.now_ns(), execution times clock.elapsed_ns(). In lockstep now_ns() is
// simulation time, which does not move while the controller works, and every simulation tick
// must be answered: a lockstep loop therefore always steps to the next deadline and never
// counts an overrun, however long the work took in host time.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "firmware_like/control/stage_stats.hpp"
#include "hal/clock.hpp"

namespace bcnav::fw::control {

class RateLoop {
 public:
  RateLoop(hal::Clock& clock, std::int64_t period_ns);

  // Names a stage for begin_stage()/end_stage(); returns its index, -1 when full.
  int add_stage(std::string_view name) { return stats_.add_stage(name); }

  // Deadline 0 is first_deadline_ns. Clears the counters and statistics (not the stage names).
  void start(std::int64_t first_deadline_ns);

  // Moves the grid so that the next deadline is first_deadline_ns, keeping every statistic
  // and counter (lockstep: the simulation restarted and its time began again from 0).
  void rebase(std::int64_t first_deadline_ns) {
    start_ns_ = first_deadline_ns;
    index_ = 0;
  }

  // Sleeps until the current deadline. kReached: the tick runs now; its start jitter (now -
  // deadline) is recorded. kTimedOut: the deadline was not reached (lockstep: the simulation
  // is late); call wait() again for the same deadline, nothing is counted. kStopped: shut down.
  hal::Wake wait();

  // After the tick's work: steps to the next deadline. If that one has already passed, the tick
  // overran: one overrun is counted, the missed deadlines are skipped (counted as skipped
  // cycles, never run back to back) and the next deadline is the first one still in the future.
  void finish();

  // Execution time of stage i within this tick, from clock.elapsed_ns().
  void begin_stage(std::size_t i) {
    if (i < stage_begin_ns_.size()) stage_begin_ns_[i] = clock_.elapsed_ns();
  }
  void end_stage(std::size_t i) {
    if (i < stage_begin_ns_.size())
      stats_.record_stage(i, clock_.elapsed_ns() - stage_begin_ns_[i]);
  }

  // Times one stage for the lifetime of the object.
  class ScopedStage {
   public:
    ScopedStage(RateLoop& loop, std::size_t stage) : loop_(loop), stage_(stage) {
      loop_.begin_stage(stage_);
    }
    ~ScopedStage() { loop_.end_stage(stage_); }
    ScopedStage(const ScopedStage&) = delete;
    ScopedStage& operator=(const ScopedStage&) = delete;

   private:
    RateLoop& loop_;
    std::size_t stage_;
  };
  ScopedStage time_stage(std::size_t stage) { return ScopedStage(*this, stage); }

  // The index n of the current deadline (start + n * period); ticks run + cycles skipped.
  std::uint64_t tick_index() const { return index_; }
  std::int64_t deadline_ns() const {
    return start_ns_ + static_cast<std::int64_t>(index_) * period_ns_;
  }
  std::int64_t start_ns() const { return start_ns_; }
  std::int64_t period_ns() const { return period_ns_; }
  std::int64_t last_jitter_ns() const { return last_jitter_ns_; }
  std::uint64_t ticks() const { return stats_.ticks(); }
  std::uint64_t overruns() const { return stats_.overruns(); }
  std::uint64_t skipped_cycles() const { return stats_.skipped_cycles(); }
  std::uint64_t timeouts() const { return timeouts_; }

  const StageStats& stats() const { return stats_; }
  StageStats& stats() { return stats_; }
  hal::Clock& clock() { return clock_; }

 private:
  hal::Clock& clock_;
  std::int64_t period_ns_;
  bool lockstep_;
  std::int64_t start_ns_ = 0;
  std::uint64_t index_ = 0;
  std::int64_t last_jitter_ns_ = 0;
  std::uint64_t timeouts_ = 0;
  std::array<std::int64_t, StageStats::kMaxStages> stage_begin_ns_{};
  StageStats stats_;
};

}  // namespace bcnav::fw::control
