#include "sim_backend/node/sim_node.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <stdexcept>
#include <thread>

#include "hal/common/monotonic.hpp"
#include "idl/wire/endpoints.hpp"
#include "idl/wire/lockstep_resend.hpp"

namespace bcnav::sim {

namespace msg = bcnav::msg;

const char* to_string(ClockMode mode) {
  return mode == ClockMode::kLockstep ? "lockstep" : "realtime";
}

namespace {

using hal::monotonic_ns;
using hal::sleep_until_monotonic_ns;

std::uint32_t random_session() {
  std::random_device rd;
  std::uint32_t s = 0;
  while (s == 0) s = rd();
  return s;
}

DriveInput to_drive_input(const msg::DriveCommand& c) {
  DriveInput in;
  in.seq = c.header().seq();
  in.answers_tick = c.answers_tick();
  in.session = c.session();
  in.linear_mps = c.linear_mps();
  in.angular_rps = c.angular_rps();
  in.stop = (c.flags() & msg::DRIVE_FLAG_STOP) != 0;
  return in;
}

// What a command with non-finite velocities becomes: a stop, for the period it answers.
DriveInput stop_command(const DriveInput& bad) {
  DriveInput c = bad;
  c.linear_mps = 0.0;
  c.angular_rps = 0.0;
  c.stop = true;
  return c;
}

std::uint8_t contact_phase(ContactPhase p) {
  switch (p) {
    case ContactPhase::kBegin:
      return msg::CONTACT_BEGIN;
    case ContactPhase::kOngoing:
      return msg::CONTACT_ONGOING;
    case ContactPhase::kEnd:
      return msg::CONTACT_END;
  }
  return 0;
}

// The rings hold nothing without delays; with them, every sample pending at once.
std::size_t ring_capacity(const FaultConfig& f, double rate_hz) {
  return f.delays() ? DelayRing<float>::capacity_for(f.delay_ms, rate_hz) : 0;
}

const FaultConfig& checked(const FaultConfig& f, ClockMode clock) {
  if (const std::string why = check(f); !why.empty()) throw std::invalid_argument(why);
  if (f.delays() && clock == ClockMode::kLockstep) {
    throw std::invalid_argument(
        "delayed samples need --clock realtime (in lockstep the simulation waits for every "
        "answer: there is no wall time for a sample to be late in)");
  }
  return f;
}

}  // namespace

SimNode::SimNode(Simulation& sim, const NodeConfig& config)
    : sim_(sim),
      config_(config),
      session_(random_session()),
      scan_faults_(checked(config.fault, config.clock), FaultStream::kScan),
      camera_faults_(config.fault, FaultStream::kCamera),
      delayed_scans_(ring_capacity(config.fault, sim.config().rate_hz),
                     config.fault.delays() ? static_cast<std::size_t>(sim.config().laser.rays) : 0),
      delayed_frames_(ring_capacity(config.fault, sim.config().rate_hz / sim.config().camera_every),
                      config.fault.delays() ? sim.camera().bytes() : 0) {
  const auto& cam = sim_.config().camera;
  if (static_cast<std::size_t>(cam.width) * static_cast<std::size_t>(cam.height) * 3 >
      msg::CAMERA_MAX_BYTES) {
    throw std::invalid_argument("camera " + std::to_string(cam.width) + "x" +
                                std::to_string(cam.height) +
                                " does not fit a CameraFrame (at most 196608 bytes)");
  }
  if (sim_.config().laser.rays < 1 ||
      static_cast<std::uint32_t>(sim_.config().laser.rays) > msg::LASER_SCAN_MAX_RAYS) {
    throw std::invalid_argument("laser rays must be in 1..1440");
  }
  snapshot_.ranges.resize(static_cast<std::size_t>(sim_.config().laser.rays));
  snapshot_.rgb.resize(sim_.camera().bytes());
  tracker_ = CommandTracker(static_cast<std::int64_t>(config_.command_timeout_s * 1e9));
  dds_ = std::make_unique<wire::SimEndpoints>(
      wire::ParticipantOptions{.domain = config.domain,
                               .name = "bcnav-sim",
                               .secure_dir = config.secure_dir,
                               .identity = "sim"},
      [this](const msg::DriveCommand& c) { on_command(to_drive_input(c)); });
  dds_ready_.store(true, std::memory_order_release);
}

SimNode::~SimNode() = default;

Arrival SimNode::arrival() const {
  const int writers =
      dds_ready_.load(std::memory_order_acquire) ? std::max(dds_->drive.current(), 1) : 1;
  return {.now_ns = monotonic_ns(), .writers = writers};
}

void SimNode::report_foreign() {
  if (const std::uint32_t foreign = tracker_.take_foreign_event()) {
    std::printf(
        "[bcnav-sim] a second controller (session %08x) publishes drive commands while session "
        "%08x drives: its commands are refused until that one has been silent %.2f s\n",
        foreign, tracker_.owner().value_or(0), config_.command_timeout_s);
  }
}

void SimNode::on_command(const DriveInput& cmd) {
  std::lock_guard lock(mutex_);
  if (config_.clock == ClockMode::kLockstep) {
    const CommandVerdict v = tracker_.on_lockstep(cmd, current_tick_, answered_, arrival());
    if (v == CommandVerdict::kAccepted || v == CommandVerdict::kInvalid) {
      command_ = v == CommandVerdict::kAccepted ? cmd : stop_command(cmd);
      answered_ = true;
      answered_cv_.notify_all();
    }
  } else {
    const CommandVerdict v = tracker_.on_realtime(cmd, arrival());
    if (v == CommandVerdict::kAccepted || v == CommandVerdict::kInvalid) {
      command_ = v == CommandVerdict::kAccepted ? cmd : stop_command(cmd);
      command_time_ns_ = monotonic_ns();
    }
  }
}

void SimNode::sense(std::int64_t stamp_ns) {
  snapshot_.stamp_ns = stamp_ns;
  snapshot_.state = sim_.state();
  sim_.scan(snapshot_.ranges);
  snapshot_.has_frame = sim_.camera_due();
  if (snapshot_.has_frame) sim_.render(snapshot_.rgb);
  snapshot_.scan_fate = scan_faults_.next();
  snapshot_.camera_fate = snapshot_.has_frame ? camera_faults_.next() : FaultAction::kPass;
}

bool SimNode::write_scan(std::int64_t stamp_ns, std::span<const float> ranges) {
  const bool ok = dds_->scan.publish([&](msg::LaserScan& s) {
    const LaserConfig& lc = sim_.laser().config();
    s.header().stamp_ns(stamp_ns);
    s.angle_min_rad(0.0f);
    s.angle_increment_rad(static_cast<float>(sim_.laser().angle_increment()));
    s.range_min_m(static_cast<float>(lc.range_min_m));
    s.range_max_m(static_cast<float>(lc.range_max_m));
    s.count(static_cast<std::uint32_t>(lc.rays));
    std::copy(ranges.begin(), ranges.end(), s.ranges_m().begin());
  });
  ++(ok ? stats_.scans : stats_.failed_writes);
  return ok;
}

bool SimNode::write_camera(std::int64_t stamp_ns, std::span<const std::uint8_t> rgb) {
  const CameraConfig& cc = sim_.camera().config();
  // Copied into the middleware's loaned sample (shared memory with data-sharing).
  const bool ok = dds_->camera.publish([&](msg::CameraFrame& f) {
    f.header().stamp_ns(stamp_ns);
    f.hfov_rad(static_cast<float>(cc.hfov_rad));
    f.width(static_cast<std::uint16_t>(cc.width));
    f.height(static_cast<std::uint16_t>(cc.height));
    f.step_bytes(static_cast<std::uint16_t>(cc.width * 3));
    f.encoding(msg::ENCODING_RGB8);
    f.reserved(0);
    std::copy(rgb.begin(), rgb.end(), f.data().begin());
  });
  ++(ok ? stats_.frames : stats_.failed_writes);
  return ok;
}

bool SimNode::offer_scan(std::int64_t stamp_ns, FaultAction fate) {
  const std::span<const float> ranges(snapshot_.ranges);
  switch (fate) {
    case FaultAction::kPass:
      return write_scan(stamp_ns, ranges);
    case FaultAction::kDrop:
      dds_->scan.inject_seq_gap(1);  // lost on the wire: the reader sees the gap
      ++stats_.faults.scans_dropped;
      return false;
    case FaultAction::kDelay:
      if (delayed_scans_.full()) {  // the loop ran late: the oldest goes now, early
        write_scan(delayed_scans_.front().stamp_ns, delayed_scans_.front().payload);
        delayed_scans_.pop();
        ++stats_.faults.released_early;
      }
      delayed_scans_.push(stamp_ns + static_cast<std::int64_t>(config_.fault.delay_ms * 1e6),
                          stamp_ns, ranges);
      ++stats_.faults.scans_delayed;
      return false;
  }
  return false;
}

bool SimNode::offer_camera(std::int64_t stamp_ns, FaultAction fate) {
  const std::span<const std::uint8_t> rgb(snapshot_.rgb);
  switch (fate) {
    case FaultAction::kPass:
      return write_camera(stamp_ns, rgb);
    case FaultAction::kDrop:
      dds_->camera.inject_seq_gap(1);
      ++stats_.faults.frames_dropped;
      return false;
    case FaultAction::kDelay:
      if (delayed_frames_.full()) {
        write_camera(delayed_frames_.front().stamp_ns, delayed_frames_.front().payload);
        delayed_frames_.pop();
        ++stats_.faults.released_early;
      }
      delayed_frames_.push(stamp_ns + static_cast<std::int64_t>(config_.fault.delay_ms * 1e6),
                           stamp_ns, rgb);
      ++stats_.faults.frames_delayed;
      return false;
  }
  return false;
}

void SimNode::flush_delayed(std::int64_t now_ns) {
  while (delayed_scans_.due(now_ns)) {
    write_scan(delayed_scans_.front().stamp_ns, delayed_scans_.front().payload);
    delayed_scans_.pop();
  }
  while (delayed_frames_.due(now_ns)) {
    write_camera(delayed_frames_.front().stamp_ns, delayed_frames_.front().payload);
    delayed_frames_.pop();
  }
}

void SimNode::sleep_flushing(std::int64_t deadline_ns) {
  for (;;) {
    std::int64_t wake = deadline_ns;
    if (auto r = delayed_scans_.next_release_ns()) wake = std::min(wake, *r);
    if (auto r = delayed_frames_.next_release_ns()) wake = std::min(wake, *r);
    sleep_until_monotonic_ns(wake);
    flush_delayed(monotonic_ns());
    if (wake >= deadline_ns) return;
  }
}

void SimNode::publish_tick(bool repeat) {
  const std::int64_t stamp_ns = snapshot_.stamp_ns;
  const RobotState& st = snapshot_.state;
  std::uint8_t published = 0;
  auto count_write = [this](bool ok, std::uint64_t& counter) {
    if (ok) {
      ++counter;
    } else {
      ++stats_.failed_writes;
    }
    return ok;
  };

  // A dropped or held-back sample is not listed in the tick's SimTick: nobody waits for it.
  if (offer_scan(stamp_ns, snapshot_.scan_fate)) published |= msg::PUBLISHED_SCAN;

  if (count_write(dds_->pose.publish([&](msg::Pose2D& p) {
        p.header().stamp_ns(stamp_ns);
        p.x_m(st.pose.x);
        p.y_m(st.pose.y);
        p.yaw_rad(st.pose.yaw);
        p.forward_mps(st.forward_mps);
        p.yaw_rate_rps(st.yaw_rate_rps);
      }),
                  stats_.poses)) {
    published |= msg::PUBLISHED_POSE;
  }

  if (snapshot_.has_frame && offer_camera(stamp_ns, snapshot_.camera_fate)) {
    published |= msg::PUBLISHED_CAMERA;
  }

  // A repeat's SimTick still lists the contacts it does not resend (wire/lockstep_resend.hpp),
  // so the original and the repeat describe the same tick.
  if (repeat && !sim_.contacts().empty()) published |= msg::PUBLISHED_CONTACT;
  const bool with_contacts = wire::publishes_contacts(repeat);
  for (const ContactReport& c :
       with_contacts ? sim_.contacts() : std::span<const ContactReport>()) {
    if (count_write(dds_->contact.publish([&](msg::Contact& m) {
          m.header().stamp_ns(stamp_ns);
          m.point_x_m(c.point.x());
          m.point_y_m(c.point.y());
          m.normal_x(c.normal.x());
          m.normal_y(c.normal.y());
          m.depth_m(c.depth_m);
          m.force_n(c.force_n);
          m.surface_id(c.surface_id);
          m.contacts_total(sim_.contacts_total());
          m.phase(contact_phase(c.phase));
        }),
                    stats_.contact_samples)) {
      published |= msg::PUBLISHED_CONTACT;
    }
  }
  stats_.contacts_total = sim_.contacts_total();

  count_write(dds_->clock.publish([&](msg::SimTick& t) {
    t.header().stamp_ns(stamp_ns);
    t.tick(sim_.tick());
    t.period_ns(sim_.period_ns());
    t.session(session_);
    t.clock_mode(config_.clock == ClockMode::kLockstep ? msg::CLOCK_MODE_LOCKSTEP
                                                       : msg::CLOCK_MODE_REALTIME);
    t.published(published);
  }),
              stats_.clock_samples);
}

bool SimNode::done() const {
  return config_.duration_s > 0.0 &&
         static_cast<double>(sim_.stamp_ns()) * 1e-9 >= config_.duration_s - 1e-9;
}

void SimNode::print_status(bool force) {
  if (config_.print_every_s <= 0.0) return;
  const double t = static_cast<double>(sim_.stamp_ns()) * 1e-9;
  if (!force && t + 1e-9 < next_print_s_) return;
  next_print_s_ = t + config_.print_every_s;
  const RobotState st = sim_.state();
  CommandStats cs;
  {
    std::lock_guard lock(mutex_);
    cs = tracker_.stats();
  }
  std::printf(
      "[bcnav-sim] t=%7.2fs tick=%-6llu published: scan %llu pose %llu camera %llu contact %llu "
      "clock %llu | drive %llu (dup %llu stale %llu future %llu invalid %llu lost %llu resets "
      "%llu foreign %llu) | "
      "x=%.2f y=%.2f yaw=%.1fdeg v=%.2f w=%.2f contacts=%llu\n",
      t, static_cast<unsigned long long>(sim_.tick()),
      static_cast<unsigned long long>(stats_.scans), static_cast<unsigned long long>(stats_.poses),
      static_cast<unsigned long long>(stats_.frames),
      static_cast<unsigned long long>(stats_.contact_samples),
      static_cast<unsigned long long>(stats_.clock_samples),
      static_cast<unsigned long long>(cs.accepted), static_cast<unsigned long long>(cs.duplicates),
      static_cast<unsigned long long>(cs.stale), static_cast<unsigned long long>(cs.future),
      static_cast<unsigned long long>(cs.invalid), static_cast<unsigned long long>(cs.lost),
      static_cast<unsigned long long>(cs.peer_resets), static_cast<unsigned long long>(cs.foreign),
      st.pose.x, st.pose.y, st.pose.yaw * 180.0 / M_PI, st.forward_mps, st.yaw_rate_rps,
      static_cast<unsigned long long>(sim_.contacts_total()));
  std::fflush(stdout);
}

void SimNode::run_lockstep(const std::atomic<bool>& stop) {
  // Give discovery a moment so tick 0 is not published into the void; resends cover the rest.
  const std::int64_t wait_until =
      monotonic_ns() + static_cast<std::int64_t>(config_.peer_wait_s * 1e9);
  const int readers = std::max(1, config_.min_readers);
  while (!stop && monotonic_ns() < wait_until && !dds_->controller_matched(readers)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }

  bool peer_seen = false;
  while (!stop && !done()) {
    {
      std::lock_guard lock(mutex_);
      current_tick_ = sim_.tick();
      answered_ = false;
    }
    sense(sim_.stamp_ns());
    publish_tick(/*repeat=*/false);
    ++stats_.ticks;

    DriveInput cmd;
    {
      std::unique_lock lock(mutex_);
      wire::ResendSchedule resend(config_.resend_after_s, monotonic_ns());
      std::int64_t last_warning = monotonic_ns();
      while (!answered_ && !stop) {
        answered_cv_.wait_for(lock, std::chrono::milliseconds(20));
        if (tracker_.take_reset_event()) {
          std::printf("[bcnav-sim] controller restarted (new session) at tick %llu\n",
                      static_cast<unsigned long long>(current_tick_));
        }
        report_foreign();
        if (answered_ || stop) break;
        const std::int64_t now = monotonic_ns();
        const int peers = dds_->drive.current();
        if (peers > 0) peer_seen = true;
        if (resend.due(now)) {
          lock.unlock();
          publish_tick(/*repeat=*/true);
          ++stats_.resends;
          lock.lock();
        }
        if (now - last_warning > 5'000'000'000LL) {
          last_warning = now;
          std::printf(
              "[bcnav-sim] lockstep: waiting for a drive command answering tick %llu (%s)\n",
              static_cast<unsigned long long>(current_tick_),
              peers == 0 ? (peer_seen ? "controller lost" : "no controller yet")
                         : "controller matched but silent");
          std::fflush(stdout);
        }
      }
      cmd = command_;
      if (answered_) peer_seen = true;  // so a controller gone later is "lost", not "not yet"
    }
    if (stop) break;
    if (cmd.stop) {
      sim_.command(0.0, 0.0);
    } else {
      sim_.command(cmd.linear_mps, cmd.angular_rps);
    }
    sim_.advance();
    print_status(false);
  }
}

void SimNode::run_realtime(const std::atomic<bool>& stop) {
  const std::int64_t period = sim_.period_ns();
  std::int64_t next = monotonic_ns();
  bool timed_out = true;  // no command yet
  while (!stop && !done()) {
    sense(monotonic_ns());
    publish_tick(/*repeat=*/false);
    ++stats_.ticks;

    next += period;
    const std::int64_t now = monotonic_ns();
    if (now > next) {
      // Overrun: skip the missed periods rather than running them back to back.
      ++stats_.overruns;
      const std::int64_t missed = (now - next) / period + 1;
      stats_.skipped_periods += static_cast<std::uint64_t>(missed);
      next += missed * period;
    }
    sleep_flushing(next);

    DriveInput cmd;
    std::int64_t received = -1;
    {
      std::lock_guard lock(mutex_);
      cmd = command_;
      received = command_time_ns_;
      if (tracker_.take_reset_event()) {
        std::printf("[bcnav-sim] controller restarted (new session)\n");
      }
      report_foreign();
    }
    const bool fresh =
        received >= 0 &&
        monotonic_ns() - received <= static_cast<std::int64_t>(config_.command_timeout_s * 1e9);
    if (!fresh && !timed_out) {
      ++stats_.command_timeouts;
      std::printf("[bcnav-sim] realtime: no drive command for %.2f s, stopping the robot\n",
                  config_.command_timeout_s);
    }
    timed_out = !fresh;
    if (fresh && !cmd.stop) {
      sim_.command(cmd.linear_mps, cmd.angular_rps);
    } else {
      sim_.command(0.0, 0.0);
    }
    sim_.advance();
    print_status(false);
  }
}

NodeStats SimNode::run(const std::atomic<bool>& stop) {
  const std::int64_t start = monotonic_ns();
  next_print_s_ = 0.0;
  if (config_.clock == ClockMode::kLockstep) {
    run_lockstep(stop);
  } else {
    run_realtime(stop);
  }
  // The last samples may still be in flight to a reader (a recorder stopped as soon as this
  // process exits would lose the end of the run): give the reliable topics a moment to be
  // acknowledged by every matched reader, 1 s for all of them.
  dds_->wait_for_acknowledgments(std::chrono::seconds(1));
  stats_.faults.pending_at_exit = delayed_scans_.size() + delayed_frames_.size();
  print_status(true);
  stats_.sim_s = static_cast<double>(sim_.stamp_ns()) * 1e-9;
  stats_.wall_s = static_cast<double>(monotonic_ns() - start) * 1e-9;
  std::lock_guard lock(mutex_);
  stats_.commands = tracker_.stats();
  return stats_;
}

}  // namespace bcnav::sim
