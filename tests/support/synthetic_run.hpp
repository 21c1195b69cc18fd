// Writes synthetic runs as bcnav-record and the controller would: an MCAP file with the
// generated types serialized by their PubSubTypes (encapsulation header included), and an
// event log CSV. Tests build recordings with known answers instead of depending on files (the
// analysis tests, bcnav-report's over a synthetic experiment folder, bcnav-train's).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "bcnav_msgs/ActivationsPubSubTypes.h"
#include "bcnav_msgs/CameraFramePubSubTypes.h"
#include "bcnav_msgs/ContactPubSubTypes.h"
#include "bcnav_msgs/DriveCommandPubSubTypes.h"
#include "bcnav_msgs/LaserScanPubSubTypes.h"
#include "bcnav_msgs/Pose2DPubSubTypes.h"
#include "bcnav_msgs/SimTickPubSubTypes.h"
#include "idl/mcap/mcap.hpp"
#include "tests/support/cdr.hpp"

namespace bcnav::test {

inline std::int64_t ns(double s) {
  return static_cast<std::int64_t>(s * 1e9 + 0.5);
}

class McapRun {
 public:
  // Small chunks, so that a cut file keeps some; uncompressed unless asked (bcnav-record's
  // default is zstd).
  explicit McapRun(const std::string& path,
                   mcap::Compression compression = mcap::Compression::kNone)
      : w_(path, options(compression)) {}
  ~McapRun() { w_.close(); }

  void tick(double t) {
    msg::SimTick m;
    m.header().stamp_ns(ns(t));
    m.tick(tick_++);
    m.clock_mode(msg::CLOCK_MODE_LOCKSTEP);
    put("bcnav/clock", "bcnav::msg::SimTick", to_cdr<msg::SimTickPubSubType>(m));
  }
  // A full turn of rays, ray i at i * 2 pi / n counter-clockwise from ahead.
  void scan(double t, const std::vector<float>& ranges, float range_max = 10.0f) {
    if (!scan_) scan_ = std::make_unique<msg::LaserScan>();
    scan_->header().stamp_ns(ns(t));
    scan_->angle_min_rad(0.0f);
    scan_->angle_increment_rad(
        static_cast<float>(2.0 * std::numbers::pi / static_cast<double>(ranges.size())));
    scan_->range_min_m(0.05f);
    scan_->range_max_m(range_max);
    scan_->count(static_cast<std::uint32_t>(ranges.size()));
    std::copy(ranges.begin(), ranges.end(), scan_->ranges_m().begin());
    put("bcnav/scan", "bcnav::msg::LaserScan", to_cdr<msg::LaserScanPubSubType>(*scan_));
  }
  void pose(double t, double x, double y, double yaw, double v = 0) {
    msg::Pose2D m;
    m.header().stamp_ns(ns(t));
    m.x_m(x);
    m.y_m(y);
    m.yaw_rad(yaw);
    m.forward_mps(v);
    put("bcnav/pose", "bcnav::msg::Pose2D", to_cdr<msg::Pose2DPubSubType>(m));
  }
  void drive(double t, double linear, double angular) {
    msg::DriveCommand m;
    m.header().stamp_ns(ns(t));
    m.linear_mps(linear);
    m.angular_rps(angular);
    put("bcnav/drive", "bcnav::msg::DriveCommand", to_cdr<msg::DriveCommandPubSubType>(m));
  }
  void contact(double t, std::uint8_t phase, double x = 0, double y = 0) {
    msg::Contact m;
    m.header().stamp_ns(ns(t));
    m.point_x_m(x);
    m.point_y_m(y);
    m.surface_id(2);
    m.phase(phase);
    put("bcnav/contact", "bcnav::msg::Contact", to_cdr<msg::ContactPubSubType>(m));
  }
  void activations(double t, std::uint8_t cells, const std::vector<float>& predicted,
                   const std::vector<float>& target, float loss) {
    msg::Activations m;
    m.header().stamp_ns(ns(t));
    for (std::size_t i = 0; i < predicted.size(); ++i) {
      m.predicted()[i] = predicted[i];
      m.target()[i] = target[i];
    }
    m.loss(loss);
    m.cells(cells);
    m.count(static_cast<std::uint8_t>(predicted.size()));
    put("bcnav/activations", "bcnav::msg::Activations", to_cdr<msg::ActivationsPubSubType>(m));
  }
  // A frame of 3-byte pixels (RGB8 unless told), rows packed (3 * width bytes each); the rest
  // of the message's buffer zero.
  void camera(double t, int width, int height, const std::vector<std::uint8_t>& rgb,
              std::uint8_t encoding = msg::ENCODING_RGB8) {
    if (!frame_) frame_ = std::make_unique<msg::CameraFrame>();  // 192 KiB: not on the stack
    frame_->header().stamp_ns(ns(t));
    frame_->width(static_cast<std::uint16_t>(width));
    frame_->height(static_cast<std::uint16_t>(height));
    frame_->step_bytes(static_cast<std::uint16_t>(3 * width));
    frame_->encoding(encoding);
    if (rgb.size() > frame_->data().size()) throw std::invalid_argument("camera frame too large");
    std::fill(frame_->data().begin(), frame_->data().end(), std::uint8_t{0});
    std::copy(rgb.begin(), rgb.end(), frame_->data().begin());
    put("bcnav/camera", "bcnav::msg::CameraFrame", to_cdr<msg::CameraFramePubSubType>(*frame_));
  }

 private:
  static mcap::WriterOptions options(mcap::Compression compression) {
    mcap::WriterOptions o;
    o.compression = compression;
    o.chunk_bytes = 1024;
    return o;
  }
  void put(const std::string& topic, const std::string& type,
           const std::vector<std::uint8_t>& cdr) {
    auto it = channels_.find(topic);
    if (it == channels_.end()) {
      const auto s = w_.add_schema(type, "omgidl", "// synthetic");
      it = channels_.emplace(topic, w_.add_channel(s, topic, "cdr")).first;
    }
    log_ns_ += 1000;
    w_.write(it->second, seq_++, log_ns_, log_ns_, cdr);
  }
  mcap::Writer w_;
  std::unique_ptr<msg::CameraFrame> frame_;
  std::unique_ptr<msg::LaserScan> scan_;
  std::map<std::string, std::uint16_t> channels_;
  std::uint64_t log_ns_ = 1'700'000'000'000'000'000ULL;
  std::uint32_t seq_ = 0;
  std::uint64_t tick_ = 0;
};

// The controller's event log format (firmware_like/control/event_log.cpp).
class EventLogWriter {
 public:
  explicit EventLogWriter(const std::string& path) : out_(path) {
    out_ << "kind,stamp_ns,tick,v0,v1,v2,v3,text\n";
  }
  void row(const std::string& kind, double t, double v0, double v1 = 0, double v2 = 0,
           double v3 = 0, const std::string& text = "") {
    out_ << kind << "," << ns(t) << "," << tick_++ << "," << v0 << "," << v1 << "," << v2 << ","
         << v3 << ",\"" << text << "\"\n";
  }
  void raw(const std::string& line) { out_ << line << "\n"; }

 private:
  std::ofstream out_;
  std::uint64_t tick_ = 0;
};

// A 4 m square room (robot radius 0.25 m), spawn at (1, 1), named `name`; `partition` adds a
// wall at x = 2 from y = 0 to y = 4 that cuts the room in two.
inline std::string room_yaml(bool partition = false, const std::string& name = "ana_room") {
  std::string y = "bcnav_world: 1\nname: " + name + "\n";
  y += R"(role: test
textures:
  grey: {kind: solid, colors: [[128, 128, 128]]}
floor: grey
ceiling: grey
walls:
  - {polygon: [[0, 0], [4, 0], [4, 4], [0, 4]], texture: grey}
)";
  if (partition) y += "  - {polygon: [[2, 0], [2, 4]], closed: false, texture: grey}\n";
  y += "spawns: [{x: 1, y: 1, yaw_deg: 0}]\n";
  return y;
}

}  // namespace bcnav::test
