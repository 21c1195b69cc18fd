// A controller on the fake board with the small network (128 x 128 input), for tests that
// script the inputs tick by tick.
#pragma once

#include <atomic>
#include <functional>
#include <memory>

#include "firmware_like/control/controller.hpp"
#include "firmware_like/nn/model.hpp"
#include "tests/unit/control/fake_board.hpp"

namespace bcnav::test {

inline constexpr std::int64_t kPeriod = 50'000'000;  // 20 Hz
inline constexpr int kSide = 128;

struct Inputs {  // what the board offers at one tick; the script edits it
  bool scan = true, pose = true, frame = false;
  hal::ScanData scan_data;
  hal::ImageData frame_data;
  hal::PoseData pose_data;
};

struct Harness {
  explicit Harness(fw::control::ControllerConfig config = default_config(), bool int8 = false)
      : fake(kPeriod) {
    config.inference = int8 ? fw::control::Inference::kInt8 : fw::control::Inference::kFloat;
    fw::nn::NetworkOptions no;
    no.seed = 3;
    learner = std::make_unique<fw::control::InlineLearner>(
        fw::nn::make_model(fw::nn::Shape::kSmall, fw::cells::cell_count(config.labels.kind), no),
        int8);
    log = std::make_unique<fw::control::EventLog>("");
    fake.drive.commands.reserve(10000);
    fake.telemetry.activations.reserve(10000);
    fake.telemetry.statuses.reserve(1000);
    controller = std::make_unique<fw::control::Controller>(fake.board(), *learner, *log, config);
    fake.clock.before_tick = [this](std::int64_t t) {
      const auto k = static_cast<int>(t / kPeriod);
      Inputs in;
      in.frame = k % 2 == 0;
      in.scan_data = scan_at(t, 5.0f, 5.0f);
      in.pose_data = pose_at(t);
      in.frame_data = frame_at(t, kSide, kSide, k);
      if (script) script(k, in);
      if (in.scan) fake.scanner.offer(in.scan_data);
      if (in.pose) fake.pose.offer(in.pose_data);
      if (in.frame) fake.camera.offer(in.frame_data);
    };
  }

  static fw::control::ControllerConfig default_config() {
    fw::control::ControllerConfig c;
    c.monitor.image_width = kSide;
    c.monitor.image_height = kSide;
    return c;
  }

  // Runs `ticks` ticks from where the clock stands.
  void run(int ticks) {
    std::atomic<bool> stop{false};
    controller->run(stop, ticks * kPeriod);
  }
  const hal::DriveCommand& command(int tick) const {
    return fake.drive.commands.at(static_cast<std::size_t>(tick));
  }

  FakeBoard fake;
  std::unique_ptr<fw::control::Learner> learner;
  std::unique_ptr<fw::control::EventLog> log;
  std::unique_ptr<fw::control::Controller> controller;
  std::function<void(int, Inputs&)> script;
};

}  // namespace bcnav::test
