// The loopback board: the simulation in-process, lockstep with the controller, and the faults
// it can inject reaching the controller's failsafe as they would over the wire.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "control/controller.hpp"
#include "hal/loopback/loopback_board.hpp"
#include "simulation/simulation.hpp"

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
  r.run(20);
  r.board.faults().freeze_scan = true;
  r.run(10);
  const auto& s = r.controller->summary();
  // Stale after 2 periods: the 3rd tick without a scan stops the robot, and so on to the end.
  EXPECT_EQ(s.failsafe_ticks, 8u);
  EXPECT_EQ(r.controller->monitor().count(Input::kScanner, Fault::kStale), 1u);
  r.board.faults().freeze_scan = false;
  r.run(10);
  EXPECT_EQ(s.failsafe_ticks, 8u) << "driving again from the first fresh scan";
  EXPECT_EQ(s.failsafe_events, 1u);
}

TEST(Loopback, InjectedBadSamplesAreNamed) {
  Rig r;
  r.run(10);
  r.board.faults().nan_range = true;
  r.run(2);
  r.board.faults().nan_range = false;
  r.board.faults().negative_range = true;
  r.run(2);
  r.board.faults().negative_range = false;
  r.board.faults().small_frame = true;
  r.run(4);
  r.board.faults().small_frame = false;
  r.run(6);
  const auto& m = r.controller->monitor();
  EXPECT_GE(m.count(Input::kScanner, Fault::kNanRange), 1u);
  EXPECT_GE(m.count(Input::kScanner, Fault::kNegativeRange), 1u);
  EXPECT_GE(m.count(Input::kCamera, Fault::kWrongImageSize), 1u);
  EXPECT_TRUE(m.ok()) << m.reason();
}

}  // namespace
}  // namespace bcnav::test
