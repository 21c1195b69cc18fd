// Builds in-memory lockstep recordings from the generated types, serialized exactly as
// bcnav-record stores them (PubSubType::serialize, encapsulation header included).
#pragma once

#include <cstdint>
#include <vector>

#include "bcnav_msgs/CameraFramePubSubTypes.h"
#include "bcnav_msgs/ContactPubSubTypes.h"
#include "bcnav_msgs/DriveCommandPubSubTypes.h"
#include "bcnav_msgs/LaserScanPubSubTypes.h"
#include "bcnav_msgs/Pose2DPubSubTypes.h"
#include "bcnav_msgs/SimTickPubSubTypes.h"
#include "hal/replay/message_source.hpp"
#include "tests/support/cdr.hpp"

namespace bcnav::test {

inline constexpr std::int64_t kPeriod = 50'000'000;  // 20 Hz

struct RecordingSpec {
  int ticks = 12;
  int contact_tick = 5;  // one contact (BEGIN) at this tick
  bool with_scan = true;
  bool with_clock = true;
};

// The values the fake controller derives from a tick's samples (and the recording holds).
inline double scan_value(int k) {
  return 0.5 + k;
}  // ranges_m[0]
inline double pose_value(int k) {
  return 0.25 * k;
}  // x_m

class RecordingBuilder {
 public:
  explicit RecordingBuilder(hal::replay::MemorySource& out) : out_(out) {}

  void scan(int k) {
    msg::LaserScan s;
    s.header().stamp_ns(k * kPeriod);
    s.header().seq(scan_seq_++);
    s.count(24);
    s.range_max_m(10.0f);
    s.angle_increment_rad(0.2618f);
    s.ranges_m()[0] = static_cast<float>(scan_value(k));
    add("bcnav/scan", "bcnav::msg::LaserScan", to_cdr<msg::LaserScanPubSubType>(s));
  }
  void pose(int k) {
    msg::Pose2D p;
    p.header().stamp_ns(k * kPeriod);
    p.header().seq(pose_seq_++);
    p.x_m(pose_value(k));
    add("bcnav/pose", "bcnav::msg::Pose2D", to_cdr<msg::Pose2DPubSubType>(p));
  }
  void camera(int k) {
    msg::CameraFrame f;
    f.header().stamp_ns(k * kPeriod);
    f.header().seq(camera_seq_++);
    f.width(4);
    f.height(2);
    f.step_bytes(12);
    f.encoding(msg::ENCODING_RGB8);
    f.data()[0] = static_cast<std::uint8_t>(k);
    add("bcnav/camera", "bcnav::msg::CameraFrame", to_cdr<msg::CameraFramePubSubType>(f));
  }
  void contact(int k, std::uint32_t total) {
    msg::Contact c;
    c.header().stamp_ns(k * kPeriod);
    c.surface_id(3);
    c.contacts_total(total);
    c.phase(msg::CONTACT_BEGIN);
    add("bcnav/contact", "bcnav::msg::Contact", to_cdr<msg::ContactPubSubType>(c));
  }
  void tick(int k, std::uint8_t published) {
    msg::SimTick t;
    t.header().stamp_ns(k * kPeriod);
    t.header().seq(tick_seq_++);
    t.tick(static_cast<std::uint64_t>(k));
    t.period_ns(kPeriod);
    t.session(77);
    t.clock_mode(msg::CLOCK_MODE_LOCKSTEP);
    t.published(published);
    add("bcnav/clock", "bcnav::msg::SimTick", to_cdr<msg::SimTickPubSubType>(t));
  }
  void drive(int k, double linear, double angular, std::uint8_t flags = 0) {
    msg::DriveCommand d;
    d.header().stamp_ns(k * kPeriod);
    d.answers_tick(static_cast<std::uint64_t>(k));
    d.linear_mps(linear);
    d.angular_rps(angular);
    d.session(1234);
    d.flags(flags);
    add("bcnav/drive", "bcnav::msg::DriveCommand", to_cdr<msg::DriveCommandPubSubType>(d));
  }
  void raw(const char* topic, const char* type, std::vector<std::uint8_t> bytes) {
    add(topic, type, std::move(bytes));
  }

  // A whole run as the simulation publishes it: scan + pose every tick, camera every other,
  // the contact at spec.contact_tick, the SimTick, then the controller's answer.
  void run(const RecordingSpec& spec) {
    for (int k = 0; k < spec.ticks; ++k) {
      std::uint8_t published = msg::PUBLISHED_POSE;
      if (spec.with_scan) {
        scan(k);
        published |= msg::PUBLISHED_SCAN;
      }
      pose(k);
      if (k % 2 == 0) {
        camera(k);
        published |= msg::PUBLISHED_CAMERA;
      }
      if (k == spec.contact_tick) {
        contact(k, 1);
        published |= msg::PUBLISHED_CONTACT;
      }
      if (spec.with_clock) tick(k, published);
      drive(k, pose_value(k), spec.with_scan ? scan_value(k) : 0.0);
    }
  }

 private:
  void add(const char* topic, const char* type, std::vector<std::uint8_t> bytes) {
    log_ns_ += 1000;
    out_.add(topic, type, log_ns_, log_ns_ - 10, std::move(bytes));
  }
  hal::replay::MemorySource& out_;
  std::uint64_t log_ns_ = 1'700'000'000'000'000'000ULL;
  std::uint64_t scan_seq_ = 0, pose_seq_ = 0, camera_seq_ = 0, tick_seq_ = 0;
};

}  // namespace bcnav::test
