// bcnav-replay dds FILE: the recorded topics republished with their recorded timing - for a
// controller in real time, or tools that watch the topics. Messages are streamed from the file
// in log-time order, decoded and published when their (scaled) offset on the replay's clock is
// due: log time by default, or the samples' stamps (--clock stamp).
#include <cstdio>
#include <map>
#include <thread>

#include "hal/common/monotonic.hpp"
#include "hal/replay/log_time_order.hpp"
#include "hal/replay/mcap_source.hpp"
#include "hal/replay/replay_timeline.hpp"
#include "tools/replay/commands.hpp"
#include "tools/replay/republisher.hpp"

namespace bcnav::tools::replay {

namespace {

using hal::monotonic_ns;  // the host clock the boards use

// How far out of log-time order a recorded message may be and still be replayed in its place;
// on the stamp clock, a stamp further behind than this is a restarted simulation.
constexpr std::uint64_t kReorderWindowNs = 2'000'000'000;

// Sleeps until `t` in slices, so a signal stops a long gap in the recording promptly.
bool sleep_until(std::int64_t t, const std::atomic<bool>& stop) {
  while (!stop.load()) {
    const std::int64_t left = t - monotonic_ns();
    if (left <= 0) return true;
    std::this_thread::sleep_for(std::chrono::nanoseconds(std::min<std::int64_t>(left, 50'000'000)));
  }
  return false;
}

}  // namespace

int run_timed(const TimedOptions& o, const std::atomic<bool>& stop) {
  try {
    wire::Participant participant({.domain = o.domain,
                                   .name = "bcnav-replay",
                                   .secure_dir = o.secure_dir,
                                   .identity = "sim"});
    std::map<std::string, std::unique_ptr<TopicRepublisher>> writers;
    for (wire::TopicId id : o.topics) {
      writers.emplace(std::string(wire::spec(id).name), make_republisher(participant, id));
    }
    // Volatile samples published before a reader matched never reach it: with --min-readers,
    // wait for the readers; without, give discovery a moment.
    if (o.min_readers > 0) {
      const std::int64_t until = monotonic_ns() + static_cast<std::int64_t>(o.reader_wait_s * 1e9);
      auto ready = [&] {
        for (const auto& [name, w] : writers) {
          if (w->matches().current() < o.min_readers) return false;
        }
        return true;
      };
      while (!ready() && monotonic_ns() < until && !stop.load()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
      if (!ready()) {
        std::fprintf(stderr,
                     "bcnav-replay: not every topic has %d reader(s) after %.1f s; "
                     "publishing anyway\n",
                     o.min_readers, o.reader_wait_s);
      }
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
    std::uint64_t published = 0, failed = 0;
    int pass = 0;
    do {
      bcnav::hal::replay::McapSource file(o.path);
      // The file's order is the recorder's, not always log-time order (docs/tools.md).
      bcnav::hal::replay::LogTimeOrder source(file, kReorderWindowNs);
      const bool by_stamp = o.clock == bcnav::hal::replay::ReplayClock::kStamp;
      bcnav::hal::replay::ReplayTimeline timeline =
          by_stamp ? bcnav::hal::replay::ReplayTimeline(static_cast<std::int64_t>(kReorderWindowNs))
                   : bcnav::hal::replay::ReplayTimeline();
      std::optional<std::int64_t> wall0;
      source.read([&](const bcnav::hal::replay::RecordedMessage& m) {
        if (stop.load()) return false;
        const auto w = writers.find(std::string(m.topic));
        if (w == writers.end()) return true;  // only the published topics make the time line
        const std::int64_t stamp = w->second->decode(source.name(), m);
        const double at_s = static_cast<double>(timeline.offset_ns(
                                by_stamp ? stamp : static_cast<std::int64_t>(m.log_time_ns))) *
                            1e-9;
        if (at_s < o.start_s) return true;
        if (o.end_s > 0.0 && at_s > o.end_s) return false;
        if (!wall0) wall0 = monotonic_ns();
        const auto due = *wall0 + static_cast<std::int64_t>((at_s - o.start_s) / o.rate * 1e9);
        if (!sleep_until(due, stop)) return false;
        (w->second->publish() ? published : failed)++;
        return true;
      });
      for (const auto& d : source.damage()) {
        std::fprintf(stderr, "bcnav-replay: %s damaged at offset %llu: %s\n", o.path.c_str(),
                     static_cast<unsigned long long>(d.offset), d.what.c_str());
      }
      ++pass;
      std::printf(
          "[bcnav-replay] pass %d: %llu samples published, %llu refused, %llu out of "
          "log-time order by more than %.0f s",
          pass, static_cast<unsigned long long>(published), static_cast<unsigned long long>(failed),
          static_cast<unsigned long long>(source.late()),
          static_cast<double>(kReorderWindowNs) * 1e-9);
      if (by_stamp) {
        std::printf(", paced by stamps, %llu clock restart(s)",
                    static_cast<unsigned long long>(timeline.restarts()));
      }
      std::printf("\n");
      std::fflush(stdout);
    } while (o.loop && !stop.load());
    for (const auto& [name, w] : writers) {
      if (!w->flush(std::chrono::seconds(2))) {
        std::fprintf(stderr, "bcnav-replay: %s: not every reader acknowledged the last samples\n",
                     name.c_str());
      }
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bcnav-replay: %s\n", e.what());
    return 1;
  }
}

}  // namespace bcnav::tools::replay
