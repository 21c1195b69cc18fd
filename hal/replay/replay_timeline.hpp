// Where a recorded message falls on a timed replay's time line, by one of two clocks:
//  - log time: when the recorder received it, i.e. the pace the run had on the wire (for a
//    lockstep run, the pace of the lockstep exchange, which is not simulation time);
//  - stamp: the sample's own header stamp, i.e. simulation time in lockstep and the robot's
//    monotonic clock in real time, whatever speed the run had on the host.
// A stamp clock can go back: a simulation that restarted stamps from 0 again. A step back of
// more than `restart_after_ns` begins a new segment that continues where the last one left off;
// smaller steps back are samples slightly out of order, due at once.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>

namespace bcnav::hal::replay {

enum class ReplayClock { kLog, kStamp };

// "log" / "stamp"; nullopt for anything else.
std::optional<ReplayClock> parse_replay_clock(std::string_view name);

class ReplayTimeline {
 public:
  // The default never restarts (log time is the recorder's own clock).
  explicit ReplayTimeline(std::int64_t restart_after_ns = std::numeric_limits<std::int64_t>::max())
      : restart_after_ns_(restart_after_ns) {}

  // Nanoseconds from the first time given, on a time line that continues across restarts;
  // never negative (a sample older than the first is due at the start).
  std::int64_t offset_ns(std::int64_t t_ns);

  // Segments begun by a step back of more than restart_after_ns.
  std::uint64_t restarts() const { return restarts_; }

 private:
  std::int64_t restart_after_ns_;
  bool started_ = false;
  std::int64_t origin_ns_ = 0;  // the current segment's first time ...
  std::int64_t base_ns_ = 0;    // ... is at this offset
  std::int64_t newest_ns_ = 0;  // the latest time of the current segment
  std::uint64_t restarts_ = 0;
};

}  // namespace bcnav::hal::replay
