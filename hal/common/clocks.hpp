// The two clocks a board can give the controller: CLOCK_MONOTONIC for real time, and the
// lockstep gate, whose time is what the simulation has reached.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>

#include "hal/clock.hpp"
#include "hal/common/monotonic.hpp"

namespace bcnav::hal {

class RealtimeClock final : public Clock {
 public:
  std::int64_t now_ns() override { return monotonic_ns(); }
  Wake sleep_until(std::int64_t deadline_ns) override {
    if (stop_.load(std::memory_order_relaxed)) return Wake::kStopped;
    sleep_until_monotonic_ns(deadline_ns);
    return stop_.load(std::memory_order_relaxed) ? Wake::kStopped : Wake::kReached;
  }
  std::int64_t elapsed_ns() override { return monotonic_ns(); }
  bool lockstep() const override { return false; }
  std::int64_t period_ns() const override { return 0; }
  // A sleep in progress ends at its deadline (at most one period); the next one does not start.
  void request_stop() { stop_.store(true, std::memory_order_relaxed); }

 private:
  std::atomic<bool> stop_{false};
};

// Lockstep time: the producer (the thread that receives the simulation's ticks) calls
// reached() once every sample of a tick is in; the control thread sleeps until the tick it
// wants. Waiting is bounded by `patience` of host time, so a lost simulation is noticed.
class LockstepClock final : public Clock {
 public:
  explicit LockstepClock(std::chrono::nanoseconds patience) : patience_(patience) {}

  void reached(std::int64_t stamp_ns, std::uint64_t tick, std::int64_t period_ns) {
    {
      std::lock_guard lock(mutex_);
      now_ns_ = stamp_ns;
      tick_ = tick;
      period_ns_ = period_ns;
      started_ = true;
    }
    cv_.notify_all();
  }
  void request_stop() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
  }

  std::int64_t now_ns() override {
    std::lock_guard lock(mutex_);
    return now_ns_;
  }
  Wake sleep_until(std::int64_t deadline_ns) override {
    std::unique_lock lock(mutex_);
    const bool ok = cv_.wait_for(lock, patience_,
                                 [&] { return stop_ || (started_ && now_ns_ >= deadline_ns); });
    if (stop_) return Wake::kStopped;
    return ok ? Wake::kReached : Wake::kTimedOut;
  }
  std::int64_t elapsed_ns() override { return monotonic_ns(); }
  bool lockstep() const override { return true; }
  std::int64_t period_ns() const override {
    std::lock_guard lock(mutex_);
    return period_ns_;
  }
  // The simulation tick the clock stands at (what a drive command answers).
  std::uint64_t tick() const {
    std::lock_guard lock(mutex_);
    return tick_;
  }
  bool started() const {
    std::lock_guard lock(mutex_);
    return started_;
  }

 private:
  std::chrono::nanoseconds patience_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::int64_t now_ns_ = 0;
  std::uint64_t tick_ = 0;
  std::int64_t period_ns_ = 0;
  bool started_ = false;
  bool stop_ = false;
};

}  // namespace bcnav::hal
