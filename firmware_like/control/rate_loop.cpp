#include "firmware_like/control/rate_loop.hpp"

#include <stdexcept>

namespace bcnav::fw::control {

RateLoop::RateLoop(hal::Clock& clock, std::int64_t period_ns)
    : clock_(clock), period_ns_(period_ns), lockstep_(clock.lockstep()) {
  // Construction is the one place that may throw: the loop cannot run without a period.
  if (period_ns_ <= 0) throw std::invalid_argument("RateLoop: period must be positive");
}

void RateLoop::start(std::int64_t first_deadline_ns) {
  start_ns_ = first_deadline_ns;
  index_ = 0;
  last_jitter_ns_ = 0;
  timeouts_ = 0;
  stats_.reset();
}

hal::Wake RateLoop::wait() {
  const std::int64_t deadline = deadline_ns();
  const hal::Wake wake = clock_.sleep_until(deadline);
  if (wake == hal::Wake::kTimedOut) ++timeouts_;
  if (wake != hal::Wake::kReached) return wake;
  last_jitter_ns_ = clock_.now_ns() - deadline;
  stats_.record_jitter(last_jitter_ns_);
  stats_.count_tick();
  return wake;
}

void RateLoop::finish() {
  const std::uint64_t next = index_ + 1;
  if (lockstep_) {
    index_ = next;
    return;
  }
  const std::int64_t now = clock_.now_ns();
  const std::int64_t next_deadline = start_ns_ + static_cast<std::int64_t>(next) * period_ns_;
  if (now <= next_deadline) {  // on time, or finishing exactly at the next deadline
    index_ = next;
    return;
  }
  // The first deadline strictly after now; computed from the start, so it stays on the grid.
  const auto first_future = static_cast<std::uint64_t>((now - start_ns_) / period_ns_) + 1;
  stats_.count_overrun(first_future - next);
  index_ = first_future;
}

}  // namespace bcnav::fw::control
