// A hal::Clock for tests whose time moves only when told: advance() moves it, sleep_until(t)
// jumps to t when t is later. A test can script what the next sleeps do: wake up late by a
// given delay, or time out (lockstep: the simulation did not reach the deadline) without
// moving time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>

#include "hal/clock.hpp"

namespace bcnav::test {

class FakeClock final : public hal::Clock {
 public:
  explicit FakeClock(std::int64_t start_ns = 0, bool lockstep = false)
      : now_(start_ns), lockstep_(lockstep) {}

  void advance(std::int64_t ns) { now_ += ns; }
  void set(std::int64_t ns) { now_ = ns; }
  // The next sleeps that reach their deadline wake up this much late, one entry each.
  void script_wake_delays(std::initializer_list<std::int64_t> delays) {
    delays_.insert(delays_.end(), delays.begin(), delays.end());
  }
  // The next n sleeps return kTimedOut and leave the time alone.
  void script_timeouts(int n) { timeouts_ += n; }
  void stop() { stopped_ = true; }
  std::size_t sleeps() const { return sleeps_; }

  std::int64_t now_ns() override { return now_; }
  hal::Wake sleep_until(std::int64_t deadline_ns) override {
    ++sleeps_;
    if (stopped_) return hal::Wake::kStopped;
    if (timeouts_ > 0) {
      --timeouts_;
      return hal::Wake::kTimedOut;
    }
    if (deadline_ns > now_) now_ = deadline_ns;
    if (!delays_.empty()) {
      now_ += delays_.front();
      delays_.pop_front();
    }
    return hal::Wake::kReached;
  }
  std::int64_t elapsed_ns() override { return now_; }
  bool lockstep() const override { return lockstep_; }
  std::int64_t period_ns() const override { return 0; }

 private:
  std::int64_t now_;
  bool lockstep_;
  std::deque<std::int64_t> delays_;
  int timeouts_ = 0;
  bool stopped_ = false;
  std::size_t sleeps_ = 0;
};

}  // namespace bcnav::test
