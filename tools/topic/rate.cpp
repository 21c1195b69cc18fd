// bcnav-topic hz / bw: arrival rate and bandwidth, with a reader QoS matching the writers'
// (reliable, keep-last depth >= theirs), so frames are not dropped on the tool's side and large
// samples (camera) are counted as they arrive. Arrivals are timed with the tool's own monotonic
// clock, read under the lock that orders them: the middleware's reception timestamps are wall
// clock and come from several receive threads, so they are neither monotonic nor in order (a
// negative minimum period was printed under load).
#include <cstdio>
#include <iostream>
#include <mutex>

#include "hal/common/monotonic.hpp"
#include "tools/introspect/raw_reader.hpp"
#include "tools/topic/common.hpp"
#include "tools/topic/window_stats.hpp"

namespace bcnav::tools::topic {

int run_hz(const CommonOptions& o, const std::string& topic_name, std::size_t window,
           bool bandwidth) {
  introspect::IntrospectionParticipant p(o.domain, "bcnav-topic", o.secure_dir, "inspector");
  const introspect::TopicInfo topic = wait_for_topic(p, topic_name, o);
  std::mutex mutex;
  WindowStats stats(window);
  std::uint64_t total = 0;
  introspect::RawReader reader(p.readers(), topic, [&](const introspect::RawSample& s) {
    std::lock_guard lock(mutex);
    stats.add(static_cast<double>(hal::monotonic_ns()) * 1e-9, s.cdr.size());
    ++total;
  });
  const auto start = std::chrono::steady_clock::now();
  const auto deadline =
      o.duration_s > 0 ? start + to_ms(o.duration_s) : std::chrono::steady_clock::time_point::max();
  // Print on a fixed one-second schedule (never drifting), and once more at the deadline.
  auto next = start;
  bool first = true;
  while (!hal::stop_requested()) {
    next = std::min(next + std::chrono::seconds(1), deadline);
    sleep_until_unless_stopped(next);
    Summary s;
    std::uint64_t n = 0;
    {
      std::lock_guard lock(mutex);
      s = stats.summary();
      n = total;
      // A reliable writer delivers its kept history in a burst when the reader matches: the
      // first second's arrivals say nothing about the rate, start the window afresh.
      if (first) stats = WindowStats(window);
    }
    char line[320];
    if (first) {
      first = false;
      std::snprintf(line, sizeof line, "%s: measuring (%llu received while matching)",
                    topic_name.c_str(), static_cast<unsigned long long>(n));
    } else if (s.samples < 2) {
      std::snprintf(line, sizeof line, "%s: waiting for samples (%llu received)",
                    topic_name.c_str(), static_cast<unsigned long long>(n));
    } else if (!bandwidth) {
      std::snprintf(line, sizeof line,
                    "%s: rate %.3f Hz  period mean %.3f ms min %.3f ms max %.3f ms stddev %.3f ms  "
                    "window %zu  received %llu lost %llu",
                    topic_name.c_str(), s.rate_hz, s.period_mean_s * 1e3, s.period_min_s * 1e3,
                    s.period_max_s * 1e3, s.period_stddev_s * 1e3, s.samples,
                    static_cast<unsigned long long>(n),
                    static_cast<unsigned long long>(reader.lost()));
    } else {
      std::snprintf(line, sizeof line,
                    "%s: %.1f B/s (%.3f MB/s)  per sample mean %.0f B min %.0f B max %.0f B  "
                    "window %zu  received %llu",
                    topic_name.c_str(), s.bytes_per_s, s.bytes_per_s / 1e6, s.size_mean, s.size_min,
                    s.size_max, s.samples, static_cast<unsigned long long>(n));
    }
    std::cout << line << std::endl;
    if (next >= deadline) break;
  }
  return 0;
}

}  // namespace bcnav::tools::topic
