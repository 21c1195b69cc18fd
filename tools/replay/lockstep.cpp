// bcnav-replay dds FILE --lockstep: plays the simulation's side of the lockstep protocol
// (docs/topics.md) from a recording, for an unchanged `bcnav-controller --clock lockstep`:
// each recorded tick's sensor samples, then its SimTick; then it waits for the DriveCommand
// answering that tick (republishing the tick every --resend-after seconds, as bcnav-sim does),
// compares it with the recorded one and goes on to the next tick.
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <thread>
#include <vector>

#include "hal/common/monotonic.hpp"
#include "hal/replay/drive_compare.hpp"
#include "hal/replay/mcap_source.hpp"
#include "hal/replay/tick_assembler.hpp"
#include "idl/wire/endpoints.hpp"
#include "idl/wire/lockstep_resend.hpp"
#include "tools/replay/commands.hpp"

namespace bcnav::tools::replay {

namespace {

namespace core = bcnav::hal::replay;

using hal::monotonic_ns;  // the host clock the boards use

std::int64_t ns(double s) {
  return static_cast<std::int64_t>(s * 1e9);
}

struct Answer {
  std::uint64_t tick;
  core::DriveValues values;
};

class LockstepSim final : public core::TickSink {
 public:
  LockstepSim(const LockstepOptions& o, const std::atomic<bool>& stop)
      : o_(o),
        stop_(stop),
        wire_({.domain = o.domain,
               .name = "bcnav-replay",
               .secure_dir = o.secure_dir,
               .identity = "sim"},
              [this](const msg::DriveCommand& c) {
                {
                  std::lock_guard lock(mutex_);
                  answers_.push_back(
                      {c.answers_tick(), {c.linear_mps(), c.angular_rps(), c.flags()}});
                }
                cv_.notify_one();
              }) {}

  bool on_tick(const core::AssembledTick& t) override {
    if (stop_.load()) return false;
    if (!peers_waited_) wait_for_peers();
    const std::uint64_t tick = t.tick->tick();
    comparator_.tick_replayed(tick);
    publish(t, /*repeat=*/false);
    wire::ResendSchedule resend(o_.resend_after_s, monotonic_ns());
    const std::int64_t give_up = monotonic_ns() + ns(o_.answer_timeout_s);
    std::unique_lock lock(mutex_);
    for (;;) {
      bool answered = false;
      for (const Answer& a : answers_) {
        comparator_.replayed(a.tick, a.values);
        if (a.tick == tick) answered = true;
      }
      answers_.clear();
      if (answered) return true;
      if (stop_.load()) return false;
      const std::int64_t now = monotonic_ns();
      if (now >= give_up) {
        throw core::ReplayError("no DriveCommand answering tick " + std::to_string(tick) +
                                " within " + std::to_string(o_.answer_timeout_s) +
                                " s (is bcnav-controller --clock lockstep running on domain " +
                                std::to_string(o_.domain) + "?)");
      }
      if (resend.due(now)) {
        lock.unlock();
        publish(t, /*repeat=*/true);
        ++resends_;
        lock.lock();
      }
      cv_.wait_for(lock, std::chrono::milliseconds(20));
    }
  }

  void on_recorded_drive(const msg::DriveCommand& c) override {
    comparator_.recorded(c.answers_tick(), {c.linear_mps(), c.angular_rps(), c.flags()});
  }

  core::ReplayReport finish() {
    std::lock_guard lock(mutex_);
    for (const Answer& a : answers_) comparator_.replayed(a.tick, a.values);
    answers_.clear();
    return comparator_.finish();
  }
  std::uint64_t resends() const { return resends_; }
  std::uint64_t refused() const { return refused_; }

 private:
  void wait_for_peers() {
    peers_waited_ = true;
    const std::int64_t until = monotonic_ns() + ns(o_.peer_wait_s);
    while (!stop_.load() && monotonic_ns() < until && !wire_.controller_matched(1)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (wire_.drive.current() == 0) {
      std::printf("[bcnav-replay] no controller matched after %.1f s; starting anyway\n",
                  o_.peer_wait_s);
      std::fflush(stdout);
    }
  }

  void publish(const core::AssembledTick& t, bool repeat) {
    auto count = [this](bool ok) {
      if (!ok) ++refused_;
    };
    if (t.scan) count(wire_.scan.publish([&](msg::LaserScan& s) { s = *t.scan; }));
    if (t.pose) count(wire_.pose.publish([&](msg::Pose2D& s) { s = *t.pose; }));
    if (t.camera) count(wire_.camera.publish([&](msg::CameraFrame& s) { s = *t.camera; }));
    if (wire::publishes_contacts(repeat)) {
      for (const msg::Contact& c : t.contacts) {
        count(wire_.contact.publish([&](msg::Contact& s) { s = c; }));
      }
    }
    // A listed sample the recording lacks is not listed: the controller would wait for it.
    count(wire_.clock.publish([&](msg::SimTick& s) {
      s = *t.tick;
      s.published(static_cast<std::uint8_t>(t.tick->published() & ~t.missing));
    }));
  }

  const LockstepOptions& o_;
  const std::atomic<bool>& stop_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<Answer> answers_;  // under mutex_: from the drive reader's listener thread
  wire::SimEndpoints wire_;      // after the above: its drive listener uses them
  core::DriveComparator comparator_;
  bool peers_waited_ = false;
  std::uint64_t resends_ = 0;
  std::uint64_t refused_ = 0;
};

}  // namespace

int run_lockstep(const LockstepOptions& o, const std::atomic<bool>& stop) {
  try {
    core::McapSource source(o.path);
    LockstepSim sim(o, stop);
    core::TickAssembler assembler(source.name(), sim);
    source.read([&](const core::RecordedMessage& m) { return assembler.add(m); });
    if (!stop.load()) assembler.finish();
    for (const auto& d : source.damage()) {
      std::printf("[bcnav-replay] %s damaged at offset %llu: %s\n", o.path.c_str(),
                  static_cast<unsigned long long>(d.offset), d.what.c_str());
    }
    const core::AssemblerCounters& c = assembler.counters();
    const core::ReplayReport r = sim.finish();
    std::printf(
        "[bcnav-replay] %llu recorded ticks (%llu resent in the recording, %llu incomplete), "
        "%llu resends now, %llu samples refused\n",
        static_cast<unsigned long long>(c.ticks), static_cast<unsigned long long>(c.repeated),
        static_cast<unsigned long long>(c.incomplete),
        static_cast<unsigned long long>(sim.resends()),
        static_cast<unsigned long long>(sim.refused()));
    std::printf("%s\n", r.line().c_str());
    std::fflush(stdout);
    if (stop.load()) return 1;
    return r.diverged() ? 3 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bcnav-replay: %s\n", e.what());
    return 1;
  }
}

}  // namespace bcnav::tools::replay
