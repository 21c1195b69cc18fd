// The simulation's half of the lockstep resend rule (docs/topics.md, lockstep protocol): a tick
// nobody answered is published again every resend period - same stamp, next seq - until it is
// answered, so a controller that joins late or restarts still gets it; a repeat carries every
// sample of the tick but the contacts, events of the last period delivered reliably once (its
// SimTick still lists them). bcnav-sim and bcnav-replay's lockstep mode both keep it; the
// controller's half (when to answer a repeat again) is hal/dds/answer_repeat.
#pragma once

#include <cmath>
#include <cstdint>

namespace bcnav::wire {

class ResendSchedule {
 public:
  // The tick was published at now_ns: its first repeat is due one period later.
  ResendSchedule(double period_s, std::int64_t now_ns)
      : period_ns_(static_cast<std::int64_t>(std::llround(period_s * 1e9))),
        next_ns_(now_ns + period_ns_) {}

  // Whether the tick is to be published again at now_ns; if it is, the next repeat is due one
  // period after now_ns.
  bool due(std::int64_t now_ns) {
    if (now_ns < next_ns_) return false;
    next_ns_ = now_ns + period_ns_;
    return true;
  }

 private:
  std::int64_t period_ns_;
  std::int64_t next_ns_;
};

// Whether a publication of a tick carries its contacts: the first does, a repeat does not.
constexpr bool publishes_contacts(bool repeat) {
  return !repeat;
}

}  // namespace bcnav::wire
