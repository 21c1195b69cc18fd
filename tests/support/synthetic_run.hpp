// Writes synthetic runs as bcnav-record and the controller would: an MCAP file with the
// generated types serialized by their PubSubTypes (encapsulation header included), and an
// event log CSV. Tests build recordings with known answers instead of depending on files (the
// analysis tests, and bcnav-report's over a synthetic experiment folder).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "bcnav_msgs/ActivationsPubSubTypes.h"
#include "bcnav_msgs/CameraFramePubSubTypes.h"
#include "bcnav_msgs/ContactPubSubTypes.h"
#include "bcnav_msgs/DriveCommandPubSubTypes.h"
#include "bcnav_msgs/Pose2DPubSubTypes.h"
#include "bcnav_msgs/SimTickPubSubTypes.h"
#include "mcap/mcap.hpp"
#include "support/cdr.hpp"

namespace bcnav::test {

inline std::int64_t ns(double s) {
  return static_cast<std::int64_t>(s * 1e9 + 0.5);
}

class McapRun {
 public:
  explicit McapRun(const std::string& path) : w_(path, options()) {}
  ~McapRun() { w_.close(); }

  void tick(double t) {
    msg::SimTick m;
    m.header().stamp_ns(ns(t));
    m.tick(tick_++);
    m.clock_mode(msg::CLOCK_MODE_LOCKSTEP);
    put("bcnav/clock", "bcnav::msg::SimTick", to_cdr<msg::SimTickPubSubType>(m));
  }
  void pose(double t, double x, double y, double yaw, double v) {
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
  // An RGB8 frame, rows packed (3 * width bytes each).
  void camera(double t, std::uint16_t width, std::uint16_t height,
              const std::vector<std::uint8_t>& rgb) {
    if (!frame_) frame_ = std::make_unique<msg::CameraFrame>();  // 192 KiB: not on the stack
    frame_->header().stamp_ns(ns(t));
    frame_->width(width);
    frame_->height(height);
    frame_->step_bytes(static_cast<std::uint16_t>(3 * width));
    frame_->encoding(msg::ENCODING_RGB8);
    if (rgb.size() > frame_->data().size()) throw std::invalid_argument("camera frame too large");
    std::copy(rgb.begin(), rgb.end(), frame_->data().begin());
    put("bcnav/camera", "bcnav::msg::CameraFrame", to_cdr<msg::CameraFramePubSubType>(*frame_));
  }

 private:
  static mcap::WriterOptions options() {
    mcap::WriterOptions o;
    o.compression = mcap::Compression::kNone;
    o.chunk_bytes = 1024;  // several chunks, so a cut file keeps some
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
