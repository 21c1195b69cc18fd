// The loopback board: the simulation in-process, lockstep with the controller, and the faults
// it can inject reaching the controller's failsafe as they would over the wire.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "firmware_like/control/controller.hpp"
#include "hal/loopback/loopback_board.hpp"
#include "sim_backend/simulation/simulation.hpp"

namespace bcnav::test {
namespace {

using namespace std::chrono_literals;
using namespace bcnav::fw;
using control::Fault;
using control::Input;

constexpr std::int64_t kPeriod = 50'000'000;

struct Rig {
  Rig() : board(sim::SimConfig{}, 20s) {
    nn::NetworkOptions no;
    learner =
        std::make_unique<control::InlineLearner>(nn::make_model(nn::Shape::kPaper, 8, no), false);
    control::ControllerConfig config;
    config.train_rate_hz = 0.1;  // training is not what these tests are about
    controller = std::make_unique<control::Controller>(board.board(), *learner, log, config);
  }
  void run(int ticks) { controller->run(stop, ticks * kPeriod); }

  hal::loopback::LoopbackBoard board;
  std::unique_ptr<control::Learner> learner;
  control::EventLog log{""};
  std::unique_ptr<control::Controller> controller;
  std::atomic<bool> stop{false};
};

TEST(Loopback, RunsInLockstepWithTheController) {
  Rig r;
  r.run(40);
  EXPECT_EQ(r.controller->summary().ticks, 40u);
  EXPECT_EQ(r.controller->summary().frames, 20u);  // the camera at 10 Hz
  EXPECT_EQ(r.controller->summary().failsafe_ticks, 0u);
  // The simulation applies the 40th answer on its own thread, a moment after the controller
  // wrote it.
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (r.board.stats().ticks < 40 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(1ms);
  }
  const auto s = r.board.stats();
  EXPECT_EQ(s.ticks, 40u);
  EXPECT_GT(s.distance_m, 0.5) << "the laser policy drives forward at the start";
}

TEST(Loopback, AFrozenScannerStopsTheRobotAndFreshScansResume) {
  Rig r;
  // No scans at simulation ticks 25..34.
  r.board.faults().from_tick = 25;
  r.board.faults().until_tick = 35;
  r.board.faults().freeze_scan = true;
  r.run(50);
  const auto& s = r.controller->summary();
  // Stale after 2 periods: the newest scan is from tick 24, so ticks 27..34 are held (8 ticks);
  // the fresh scan of tick 35 releases the robot on that tick.
  EXPECT_EQ(s.failsafe_ticks, 8u);
  EXPECT_EQ(s.failsafe_events, 1u);
  EXPECT_EQ(r.controller->monitor().count(Input::kScanner, Fault::kStale), 1u);
}

TEST(Loopback, InjectedBadSamplesAreNamed) {
  struct Case {
    const char* what;
    std::atomic<bool> hal::loopback::InjectedFaults::*flag;
    Input input;
    Fault fault;
  };
  const Case cases[] = {
      {"NaN range", &hal::loopback::InjectedFaults::nan_range, Input::kScanner, Fault::kNanRange},
      {"negative range", &hal::loopback::InjectedFaults::negative_range, Input::kScanner,
       Fault::kNegativeRange},
      {"small frame", &hal::loopback::InjectedFaults::small_frame, Input::kCamera,
       Fault::kWrongImageSize},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    Rig r;
    r.board.faults().from_tick = 10;  // two frames (ticks 10 and 12), three scans
    r.board.faults().until_tick = 13;
    (r.board.faults().*c.flag) = true;
    r.run(20);
    const auto& m = r.controller->monitor();
    EXPECT_EQ(m.count(c.input, c.fault), c.input == Input::kCamera ? 2u : 3u);
    EXPECT_TRUE(m.ok()) << m.reason();
    // A bad scan holds the robot on its own tick; a bad frame until the next good one.
    EXPECT_EQ(r.controller->summary().failsafe_ticks, c.input == Input::kCamera ? 4u : 3u);
  }
}

}  // namespace
}  // namespace bcnav::test
