#include "hal/replay/replay_timeline.hpp"

#include <algorithm>

namespace bcnav::hal::replay {

std::optional<ReplayClock> parse_replay_clock(std::string_view name) {
  if (name == "log") return ReplayClock::kLog;
  if (name == "stamp") return ReplayClock::kStamp;
  return std::nullopt;
}

std::int64_t ReplayTimeline::offset_ns(std::int64_t t_ns) {
  if (!started_) {
    started_ = true;
    origin_ns_ = newest_ns_ = t_ns;
  } else if (newest_ns_ - t_ns > restart_after_ns_) {
    // The new segment starts where the old one's newest sample was: a restarted simulation's
    // first tick follows the last tick before the restart without a pause.
    base_ns_ += newest_ns_ - origin_ns_;
    origin_ns_ = newest_ns_ = t_ns;
    ++restarts_;
  } else {
    newest_ns_ = std::max(newest_ns_, t_ns);
  }
  return std::max<std::int64_t>(0, base_ns_ + (t_ns - origin_ns_));
}

}  // namespace bcnav::hal::replay
