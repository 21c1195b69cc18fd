// The one clock of the controller. No module reads the host clock directly: the loop schedules
// against now_ns() and measures execution with elapsed_ns(), both from the board.
//  - lockstep (simulation): now_ns() is simulation time; sleep_until(t) returns when the
//    simulation has reached t and every sample it published for that instant has arrived.
//    elapsed_ns() is still a steady host clock, so stage execution times are real.
//  - real time: both are CLOCK_MONOTONIC; sleep_until is clock_nanosleep(TIMER_ABSTIME).
//  - tests: a fake clock that moves only when told to.
#pragma once

#include <cstdint>

namespace bcnav::hal {

enum class Wake : std::uint8_t {
  kReached,   // now_ns() >= the deadline
  kTimedOut,  // lockstep: the simulation did not reach it within the board's patience
  kStopped,   // the board was asked to stop (shutdown)
};

class Clock {
 public:
  virtual ~Clock() = default;
  virtual std::int64_t now_ns() = 0;
  virtual Wake sleep_until(std::int64_t deadline_ns) = 0;
  virtual std::int64_t elapsed_ns() = 0;  // steady, for execution times only
  virtual bool lockstep() const = 0;
  // The control period the board's clock runs at, or 0 when the controller chooses it
  // (real time). In lockstep the simulation's period wins: every tick must be answered.
  virtual std::int64_t period_ns() const = 0;
};

}  // namespace bcnav::hal
