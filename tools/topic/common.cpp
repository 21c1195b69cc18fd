// Signals, timeouts and topic waiting shared by the subcommands (see common.hpp).
#include "tools/topic/common.hpp"

#include <thread>

#include "hal/common/stop_signal.hpp"

namespace bcnav::tools::topic {

bool sleep_unless_stopped(std::chrono::milliseconds d) {
  return sleep_until_unless_stopped(std::chrono::steady_clock::now() + d);
}

bool sleep_until_unless_stopped(std::chrono::steady_clock::time_point until) {
  while (!hal::stop_requested()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= until) return true;
    std::this_thread::sleep_for(
        std::min<std::chrono::steady_clock::duration>(until - now, std::chrono::milliseconds(20)));
  }
  return false;
}

std::chrono::milliseconds to_ms(double seconds) {
  return std::chrono::milliseconds(static_cast<long long>(seconds * 1000.0));
}

introspect::TopicInfo wait_for_topic(introspect::IntrospectionParticipant& p,
                                     const std::string& name, const CommonOptions& o) {
  const auto deadline = std::chrono::steady_clock::now() + to_ms(o.timeout_s);
  while (!hal::stop_requested()) {
    if (p.graph().wait_for_writer(name, std::chrono::milliseconds(100))) {
      // Other writers of the same topic may be a moment behind the first.
      p.graph().wait_until_settled(std::chrono::milliseconds(300), std::chrono::milliseconds(1000));
      return *p.graph().topic(name);
    }
    if (std::chrono::steady_clock::now() >= deadline) break;
  }
  const auto t = p.graph().topic(name);
  throw UserError("topic '" + name + "' " + (t ? "has no writer" : "not found") + " on domain " +
                  std::to_string(o.domain) + " within " + std::to_string(o.timeout_s).substr(0, 4) +
                  " s");
}

}  // namespace bcnav::tools::topic
