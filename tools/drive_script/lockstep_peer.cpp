#include "tools/drive_script/lockstep_peer.hpp"

#include <algorithm>
#include <random>

#include "idl/wire/endpoints.hpp"

namespace bcnav::tools {

namespace {

enum Stream { kScan = 0, kPose, kCamera, kContact, kClock };
constexpr std::size_t kKeep = 8;  // samples kept per topic while waiting for their tick

template <class T>
void keep_bounded(std::deque<T>& q, T&& v) {
  q.push_back(std::move(v));
  while (q.size() > kKeep) q.pop_front();
}

template <class Q>
auto find_stamp(Q& q, std::int64_t stamp) {
  return std::find_if(q.rbegin(), q.rend(), [stamp](const auto& s) {
    if constexpr (requires { s->header(); }) {
      return s->header().stamp_ns() == stamp;
    } else {
      return s.header().stamp_ns() == stamp;
    }
  });
}

}  // namespace

LockstepPeer::LockstepPeer(const Options& options) : session_(options.session) {
  if (session_ == 0) {
    std::random_device rd;
    while (session_ == 0) session_ = rd();
  }
  dds_ = std::make_unique<wire::ControllerEndpoints>(
      wire::ControllerEndpoints::Options{
          .participant = {.domain = options.domain, .name = "bcnav-lockstep-peer"},
          .camera = options.want_camera,
          .telemetry = false},
      wire::ControllerEndpoints::Handlers{
          .on_scan = [this](const msg::LaserScan& s) { on_scan(s); },
          .on_camera = [this](const msg::CameraFrame& f) { on_camera(f); },
          .on_pose = [this](const msg::Pose2D& p) { on_pose(p); },
          .on_contact = [this](const msg::Contact& c) { on_contact(c); },
          .on_tick = [this](const msg::SimTick& t) { on_tick(t); }});
}

LockstepPeer::~LockstepPeer() {
  dds_.reset();
}

void LockstepPeer::check_seq(int stream, std::uint64_t seq) {
  const auto i = static_cast<std::size_t>(stream);
  if (seen_[i] && seq != last_seq_[i] + 1) {
    stats_.seq_gaps += seq > last_seq_[i] ? seq - last_seq_[i] - 1 : 1;
  }
  seen_[i] = true;
  last_seq_[i] = seq;
}

void LockstepPeer::on_scan(const msg::LaserScan& s) {
  std::lock_guard lock(mutex_);
  check_seq(kScan, s.header().seq());
  ++stats_.scans;
  keep_bounded(scans_, msg::LaserScan(s));
  cv_.notify_all();
}

void LockstepPeer::on_pose(const msg::Pose2D& p) {
  std::lock_guard lock(mutex_);
  check_seq(kPose, p.header().seq());
  ++stats_.poses;
  keep_bounded(poses_, msg::Pose2D(p));
  cv_.notify_all();
}

void LockstepPeer::on_contact(const msg::Contact& c) {
  std::lock_guard lock(mutex_);
  check_seq(kContact, c.header().seq());
  ++stats_.contacts;
  contacts_.push_back(c);
  cv_.notify_all();
}

void LockstepPeer::on_camera(const msg::CameraFrame& f) {
  auto copy = std::make_unique<msg::CameraFrame>(f);
  std::lock_guard lock(mutex_);
  check_seq(kCamera, f.header().seq());
  ++stats_.frames;
  keep_bounded(frames_, std::move(copy));
  cv_.notify_all();
}

void LockstepPeer::on_tick(const msg::SimTick& t) {
  std::lock_guard lock(mutex_);
  check_seq(kClock, t.header().seq());
  ++stats_.clocks;
  if (t.header().stamp_ns() != static_cast<std::int64_t>(t.tick()) * t.period_ns()) {
    ++stats_.stamp_errors;
  }
  if (answer_repeat_.on_sim_tick(t.session(), t.tick())) cv_.notify_all();  // next() writes it
  if (newest_tick_) {
    if (t.tick() == *newest_tick_) {
      ++stats_.repeated_ticks;  // republished while waiting for us: queued or answered already
      return;
    }
    if (t.tick() < *newest_tick_) {
      ++stats_.backwards_ticks;
      return;
    }
    if (t.tick() > *newest_tick_ + 1) stats_.skipped_ticks += t.tick() - *newest_tick_ - 1;
  }
  newest_tick_ = t.tick();
  ticks_.push_back(t);
  cv_.notify_all();
}

bool LockstepPeer::next(TickSamples& out, std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (answer_repeat_.take_due()) {
      ++stats_.answers_repeated;
      const Command c = *last_command_;
      lock.unlock();
      write(c);
      lock.lock();
      continue;
    }
    if (!ticks_.empty()) {
      const msg::SimTick& t = ticks_.front();
      const std::int64_t stamp = t.header().stamp_ns();
      const std::uint8_t p = t.published();
      auto s = find_stamp(scans_, stamp);
      auto q = find_stamp(poses_, stamp);
      auto f = find_stamp(frames_, stamp);
      const bool need_camera = (p & msg::PUBLISHED_CAMERA) && dds_->camera;
      const bool ready = (!(p & msg::PUBLISHED_SCAN) || s != scans_.rend()) &&
                         (!(p & msg::PUBLISHED_POSE) || q != poses_.rend()) &&
                         (!need_camera || f != frames_.rend());
      // Each topic arrives in order, so a sample newer than this tick on a topic that lacks
      // this tick's sample means it will never come (lost before the endpoints matched, or
      // dropped in real time): give the tick up instead of waiting for ever.
      auto newer = [stamp](const auto& q2) {
        if (q2.empty()) return false;
        if constexpr (requires { q2.back()->header(); }) {
          return q2.back()->header().stamp_ns() > stamp;
        } else {
          return q2.back().header().stamp_ns() > stamp;
        }
      };
      const bool lost = ((p & msg::PUBLISHED_SCAN) && s == scans_.rend() && newer(scans_)) ||
                        ((p & msg::PUBLISHED_POSE) && q == poses_.rend() && newer(poses_)) ||
                        (need_camera && f == frames_.rend() && newer(frames_));
      if (!ready && lost) {
        ++stats_.incomplete_ticks;
        ticks_.pop_front();
        continue;
      }
      if (ready) {
        out.tick = t;
        if (s != scans_.rend()) out.scan = *s;
        if (q != poses_.rend()) out.pose = *q;
        out.has_camera = need_camera;
        if (need_camera) out.camera = **f;
        out.contacts.clear();
        for (auto it = contacts_.begin(); it != contacts_.end();) {
          if (it->header().stamp_ns() <= stamp) {
            out.contacts.push_back(*it);
            it = contacts_.erase(it);
          } else {
            ++it;
          }
        }
        delivered_tick_ = t.tick();
        delivered_stamp_ = stamp;
        ticks_.pop_front();
        ++stats_.ticks;
        return true;
      }
    }
    if (cv_.wait_until(lock, deadline) == std::cv_status::timeout) return false;
  }
}

void LockstepPeer::answer(std::uint64_t tick, double linear_mps, double angular_rps, bool stop) {
  std::int64_t stamp = 0;
  {
    std::lock_guard lock(mutex_);
    stamp = delivered_stamp_;
  }
  // The peer's clock is the simulation's.
  send_command({.stamp_ns = stamp,
                .answers_tick = tick,
                .linear_mps = linear_mps,
                .angular_rps = angular_rps,
                .session = session_,
                .flags = stop ? msg::DRIVE_FLAG_STOP : std::uint8_t{0}});
}

void LockstepPeer::send(std::uint64_t answers_tick, double linear_mps, double angular_rps,
                        std::uint32_t session, bool skip_seq) {
  if (skip_seq) dds_->drive.inject_seq_gap(1);
  send_command({.stamp_ns = 0,
                .answers_tick = answers_tick,
                .linear_mps = linear_mps,
                .angular_rps = angular_rps,
                .session = session,
                .flags = 0});
}

void LockstepPeer::send_command(const Command& c) {
  {
    std::lock_guard lock(mutex_);
    last_command_ = c;
    answer_repeat_.on_answer_written(c.answers_tick);
  }
  write(c);
}

void LockstepPeer::write(const Command& c) {
  if (lose_next_command_) {
    lose_next_command_ = false;
    dds_->drive.inject_seq_gap(1);  // its seq is used up, as a sample lost on the wire
    return;
  }
  dds_->drive.publish([&](msg::DriveCommand& m) {
    m.header().stamp_ns(c.stamp_ns);
    m.answers_tick(c.answers_tick);
    m.linear_mps(c.linear_mps);
    m.angular_rps(c.angular_rps);
    m.session(c.session);
    m.flags(c.flags);
  });
}

PeerStats LockstepPeer::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

bool LockstepPeer::connected() const {
  return dds_->clock.current() > 0 && dds_->drive.current() > 0;
}

}  // namespace bcnav::tools
