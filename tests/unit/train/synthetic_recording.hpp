// A lockstep recording made in a test, as bcnav-record writes one: clock ticks, scans, poses,
// camera frames and the controller's activations, each topic a CDR channel of an MCAP file.
// tests/support/synthetic_run.hpp has no scans (the analysis never reads them); bcnav-train's
// labels come from them, so its tests write their own.
#pragma once

#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "bcnav_msgs/ActivationsPubSubTypes.h"
#include "bcnav_msgs/CameraFramePubSubTypes.h"
#include "bcnav_msgs/LaserScanPubSubTypes.h"
#include "bcnav_msgs/Pose2DPubSubTypes.h"
#include "bcnav_msgs/SimTickPubSubTypes.h"
#include "mcap/mcap.hpp"
#include "support/cdr.hpp"

namespace bcnav::tools::train::testing {

inline std::int64_t to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

inline mcap::WriterOptions writer_options(mcap::Compression compression) {
  mcap::WriterOptions o;
  o.compression = compression;
  o.chunk_bytes = 256 * 1024;
  return o;
}

class SyntheticRecording {
 public:
  explicit SyntheticRecording(const std::string& path,
                              mcap::Compression compression = mcap::Compression::kZstd)
      : w_(path, writer_options(compression)), frame_(std::make_unique<msg::CameraFrame>()),
        scan_(std::make_unique<msg::LaserScan>()) {}
  ~SyntheticRecording() { w_.close(); }

  void tick(double t) {
    msg::SimTick m;
    m.header().stamp_ns(to_ns(t));
    m.tick(tick_++);
    m.clock_mode(msg::CLOCK_MODE_LOCKSTEP);
    put("bcnav/clock", "bcnav::msg::SimTick", test::to_cdr<msg::SimTickPubSubType>(m));
  }
  // A full turn of rays, ray i at i * 2 pi / n counter-clockwise from ahead.
  void scan(double t, const std::vector<float>& ranges, float range_max = 10.0f) {
    scan_->header().stamp_ns(to_ns(t));
    scan_->angle_min_rad(0.0f);
    scan_->angle_increment_rad(static_cast<float>(2.0 * std::numbers::pi / static_cast<double>(ranges.size())));
    scan_->range_min_m(0.05f);
    scan_->range_max_m(range_max);
    scan_->count(static_cast<std::uint32_t>(ranges.size()));
    for (std::size_t i = 0; i < ranges.size(); ++i) scan_->ranges_m()[i] = ranges[i];
    put("bcnav/scan", "bcnav::msg::LaserScan", test::to_cdr<msg::LaserScanPubSubType>(*scan_));
  }
  void pose(double t, double x, double y, double yaw) {
    msg::Pose2D m;
    m.header().stamp_ns(to_ns(t));
    m.x_m(x);
    m.y_m(y);
    m.yaw_rad(yaw);
    put("bcnav/pose", "bcnav::msg::Pose2D", test::to_cdr<msg::Pose2DPubSubType>(m));
  }
  void camera(double t, int width, int height, const std::vector<std::uint8_t>& rgb,
              std::uint8_t encoding = msg::ENCODING_RGB8) {
    frame_->header().stamp_ns(to_ns(t));
    frame_->width(static_cast<std::uint16_t>(width));
    frame_->height(static_cast<std::uint16_t>(height));
    frame_->step_bytes(static_cast<std::uint16_t>(3 * width));
    frame_->encoding(encoding);
    std::fill(frame_->data().begin(), frame_->data().end(), std::uint8_t{0});
    std::copy(rgb.begin(), rgb.end(), frame_->data().begin());
    put("bcnav/camera", "bcnav::msg::CameraFrame", test::to_cdr<msg::CameraFramePubSubType>(*frame_));
  }
  void activations(double t, std::uint8_t cells, const std::vector<float>& target) {
    msg::Activations m;
    m.header().stamp_ns(to_ns(t));
    for (std::size_t i = 0; i < target.size(); ++i) m.target()[i] = target[i];
    m.cells(cells);
    m.count(static_cast<std::uint8_t>(target.size()));
    put("bcnav/activations", "bcnav::msg::Activations", test::to_cdr<msg::ActivationsPubSubType>(m));
  }

 private:
  void put(const std::string& topic, const std::string& type, const std::vector<std::uint8_t>& cdr) {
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

// A constant image of side x side pixels.
inline std::vector<std::uint8_t> constant_image(int side, std::uint8_t r, std::uint8_t g,
                                                std::uint8_t b) {
  std::vector<std::uint8_t> img(static_cast<std::size_t>(side) * side * 3);
  for (std::size_t i = 0; i < img.size(); i += 3) {
    img[i] = r;
    img[i + 1] = g;
    img[i + 2] = b;
  }
  return img;
}

// The ranges of tick k of the test runs: 24 rays that change from tick to tick, the one ahead
// sweeping between 0.5 and 4.5 m.
inline std::vector<float> sweeping_ranges(int k) {
  std::vector<float> r(24);
  for (int i = 0; i < 24; ++i) {
    r[static_cast<std::size_t>(i)] =
        static_cast<float>(2.5 + 2.0 * std::sin(0.37 * k + 0.9 * i));
  }
  return r;
}

}  // namespace bcnav::tools::train::testing
