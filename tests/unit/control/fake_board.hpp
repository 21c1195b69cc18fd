// A board the test scripts tick by tick: it sets what each sensor returns next, and the clock
// moves only when the loop sleeps (a lockstep-like fake of exact periods).
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "hal/board.hpp"

namespace bcnav::test {

template <class Driver, class Data>
class ScriptedSensor final : public Driver {
 public:
  // The next read() returns `sample` (once).
  void offer(const Data& sample) {
    *next_ = sample;
    pending_ = true;
  }
  bool read(Data& out) override {
    if (!pending_) return false;
    out = *next_;
    pending_ = false;
    return true;
  }

 private:
  std::unique_ptr<Data> next_ = std::make_unique<Data>();
  bool pending_ = false;
};

class FakeClock final : public hal::Clock {
 public:
  explicit FakeClock(std::int64_t period_ns) : period_ns_(period_ns) {}
  std::int64_t now_ns() override { return now_; }
  hal::Wake sleep_until(std::int64_t t) override {
    if (restart_at_ns >= 0 && t >= restart_at_ns) {
      // A lockstep simulation that restarted: time is back at 0 and the deadline unreached.
      restart_at_ns = -1;
      now_ = 0;
      return hal::Wake::kTimedOut;
    }
    if (t > now_) now_ = t;
    if (before_tick) before_tick(now_);
    return hal::Wake::kReached;
  }
  std::int64_t elapsed_ns() override { return now_; }
  bool lockstep() const override { return true; }
  std::int64_t period_ns() const override { return period_ns_; }
  // Called when the loop wakes for a tick, with the tick's time: the test offers the samples.
  std::function<void(std::int64_t)> before_tick;
  // When set, the first sleep to this time or later finds the simulation restarted.
  std::int64_t restart_at_ns = -1;

 private:
  std::int64_t period_ns_;
  std::int64_t now_ = 0;
};

class RecordingDrive final : public hal::Drive {
 public:
  void write(const hal::DriveCommand& c) override { commands.push_back(c); }
  std::vector<hal::DriveCommand> commands;  // reserved by the test before the run
};

class RecordingTelemetry final : public hal::Telemetry {
 public:
  void publish(const hal::ActivationsData& a) override { activations.push_back(a); }
  void publish(const hal::StatusData& s) override { statuses.push_back(s); }
  std::vector<hal::ActivationsData> activations;
  std::vector<hal::StatusData> statuses;
};

class FakeLink final : public hal::Link {
 public:
  hal::LinkState state() override { return value; }
  hal::LinkState value = hal::LinkState::kConnected;
};

struct FakeBoard {
  explicit FakeBoard(std::int64_t period_ns) : clock(period_ns) {}
  hal::Board board() {
    return hal::Board{clock, scanner, camera, pose, contact, drive, telemetry, link};
  }
  FakeClock clock;
  ScriptedSensor<hal::Scanner, hal::ScanData> scanner;
  ScriptedSensor<hal::Camera, hal::ImageData> camera;
  ScriptedSensor<hal::PoseSensor, hal::PoseData> pose;
  ScriptedSensor<hal::ContactSensor, hal::ContactData> contact;
  RecordingDrive drive;
  RecordingTelemetry telemetry;
  FakeLink link;
};

// A 24-ray scan, every ray `range` except ray 0 (straight ahead) at `front`.
inline hal::ScanData scan_at(std::int64_t stamp, float range, float front) {
  hal::ScanData s;
  s.stamp_ns = stamp;
  s.angle_min_rad = 0.0f;
  s.angle_increment_rad = static_cast<float>(2.0 * M_PI / 24.0);
  s.range_min_m = 0.05f;
  s.range_max_m = 10.0f;
  s.count = 24;
  for (std::uint32_t i = 0; i < s.count; ++i) s.ranges_m[i] = range;
  s.ranges_m[0] = s.ranges_m[1] = s.ranges_m[23] = front;
  return s;
}

// A w x h RGB8 frame: a horizontal gradient whose phase depends on `pattern`. Rows packed, or
// `pad` bytes of padding (0xEE) after each row's pixels.
inline hal::ImageData frame_at(std::int64_t stamp, int w, int h, int pattern, int pad = 0) {
  hal::ImageData f;
  const int step = w * 3 + pad;
  f.stamp_ns = stamp;
  f.width = static_cast<std::uint16_t>(w);
  f.height = static_cast<std::uint16_t>(h);
  f.step_bytes = static_cast<std::uint16_t>(step);
  f.encoding = hal::PixelEncoding::kRgb8;
  f.hfov_rad = 0.977f;
  if (pad > 0) f.data.fill(0xEE);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < 3; ++c) {
        f.data[static_cast<std::size_t>(y * step + x * 3 + c)] =
            static_cast<std::uint8_t>((x * 2 + y + c * 40 + pattern * 37) % 256);
      }
    }
  }
  return f;
}

inline hal::PoseData pose_at(std::int64_t stamp) {
  hal::PoseData p;
  p.stamp_ns = stamp;
  p.x_m = 1.0;
  p.y_m = 2.0;
  p.yaw_rad = 0.5;
  return p;
}

}  // namespace bcnav::test
