// The host's steady clock: for the boards, the simulation's node, the tools and the learner
// thread's bookkeeping (the staleness of published weights). The control loop's time is
// hal::Clock's, never this.
#pragma once

#include <time.h>

#include <cerrno>
#include <cstdint>

namespace bcnav::hal {

inline std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

inline void sleep_until_monotonic_ns(std::int64_t t_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(t_ns % 1'000'000'000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace bcnav::hal
