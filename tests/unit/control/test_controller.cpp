// The controller core on a scripted board: the pipeline, the modes, the failsafe and the
// learner's schedule, tick by tick.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "tests/unit/control/controller_harness.hpp"

namespace bcnav::test {
namespace {

using fw::control::Fault;
using fw::control::Input;
using fw::control::Mode;

bool is_stop(const hal::DriveCommand& c) {
  return c.stop && c.linear_mps == 0.0 && c.angular_rps == 0.0;
}

TEST(Controller, LaserModeDrivesForwardWhenClearAndTurnsInPlaceWhenBlocked) {
  Harness h;
  h.script = [](int k, Inputs& in) {
    if (k >= 10) in.scan_data = scan_at(k * kPeriod, 5.0f, 1.0f);  // a wall 1 m ahead
  };
  h.run(20);
  ASSERT_EQ(h.fake.drive.commands.size(), 20u);
  for (int k = 0; k < 10; ++k) {
    EXPECT_FALSE(h.command(k).stop) << k;
    EXPECT_DOUBLE_EQ(h.command(k).linear_mps, 1.0) << k;
    EXPECT_DOUBLE_EQ(h.command(k).angular_rps, 0.0) << k;
  }
  for (int k = 10; k < 20; ++k) {
    EXPECT_DOUBLE_EQ(h.command(k).linear_mps, 0.0) << k;
    EXPECT_DOUBLE_EQ(std::abs(h.command(k).angular_rps), 0.4) << k;
    // One direction per blockage, held while turning.
    EXPECT_EQ(h.command(k).angular_rps, h.command(10).angular_rps) << k;
  }
  // Every command is stamped with its tick's control time.
  for (int k = 0; k < 20; ++k) EXPECT_EQ(h.command(k).stamp_ns, k * kPeriod);
}

TEST(Controller, StaleScannerStopsTheRobotWithinThreeTicksAndRecovers) {
  Harness h;
  const int last_scan = 9;  // scans at ticks 0..9, none at 10..19, again from 20
  h.script = [&](int k, Inputs& in) { in.scan = k <= last_scan || k >= 20; };
  h.run(30);
  for (int k = 0; k <= last_scan; ++k) EXPECT_FALSE(h.command(k).stop) << k;
  int first_stop = -1;
  for (int k = last_scan + 1; k < 20; ++k) {
    if (first_stop < 0 && h.command(k).stop) first_stop = k;
  }
  ASSERT_GE(first_stop, 0) << "a scanner that stopped never stopped the robot";
  // The first missing scan was due at tick 10: stopped at tick 12 at the latest.
  EXPECT_LE(first_stop - (last_scan + 1), 2);
  for (int k = first_stop; k < 20; ++k) EXPECT_TRUE(is_stop(h.command(k))) << k;
  // Fresh valid data at tick 20: it drives again on that tick.
  for (int k = 20; k < 30; ++k) EXPECT_FALSE(h.command(k).stop) << k;
  EXPECT_EQ(h.controller->monitor().count(Input::kScanner, Fault::kStale), 1u);
  EXPECT_EQ(h.controller->summary().failsafe_events, 1u);
}

TEST(Controller, StaleCameraStopsTheRobotWithinThreeTicksOfTheMissedFrame) {
  Harness h;
  h.script = [](int k, Inputs& in) { in.frame = in.frame && (k <= 10 || k >= 30); };
  h.run(40);
  // Frames at even ticks up to 10; the next was due at 12.
  int first_stop = -1;
  for (int k = 0; k < 30; ++k) {
    if (first_stop < 0 && h.command(k).stop) first_stop = k;
  }
  ASSERT_GE(first_stop, 12);
  EXPECT_LE(first_stop, 12 + 3);
  EXPECT_FALSE(h.command(39).stop);
  EXPECT_EQ(h.controller->monitor().count(Input::kCamera, Fault::kStale), 1u);
}

TEST(Controller, EachKindOfBadInputStopsTheSameTickAndIsNamed) {
  struct Case {
    const char* what;
    std::function<void(Inputs&)> spoil;
    Input input;
    Fault fault;
    const char* words;
  };
  const Case cases[] = {
      {"NaN range", [](Inputs& in) { in.scan_data.ranges_m[5] = std::nanf(""); }, Input::kScanner,
       Fault::kNanRange, "scanner"},
      {"Inf range", [](Inputs& in) { in.scan_data.ranges_m[5] = INFINITY; }, Input::kScanner,
       Fault::kInfRange, "scanner"},
      {"negative range", [](Inputs& in) { in.scan_data.ranges_m[5] = -0.5f; }, Input::kScanner,
       Fault::kNegativeRange, "scanner"},
      {"absurd range", [](Inputs& in) { in.scan_data.ranges_m[5] = 5000.0f; }, Input::kScanner,
       Fault::kAbsurdRange, "scanner"},
      {"no rays", [](Inputs& in) { in.scan_data.count = 0; }, Input::kScanner, Fault::kBadRayCount,
       "scanner"},
      {"wrong frame size",
       [](Inputs& in) {
         in.frame = true;
         in.frame_data.width = 64;
         in.frame_data.step_bytes = 64 * 3;
       },
       Input::kCamera, Fault::kWrongImageSize, "camera"},
      {"wrong encoding",
       [](Inputs& in) {
         in.frame = true;
         in.frame_data.encoding = hal::PixelEncoding::kMono8;
       },
       Input::kCamera, Fault::kWrongEncoding, "camera"},
      {"NaN pose", [](Inputs& in) { in.pose_data.x_m = std::nan(""); }, Input::kPose,
       Fault::kNonFinitePose, "pose"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    Harness h;
    h.script = [&](int k, Inputs& in) {
      if (k == 8) c.spoil(in);
    };
    h.run(8);
    EXPECT_FALSE(h.command(7).stop);
    const std::uint64_t forwards = h.controller->summary().forwards;
    h.run(1);
    EXPECT_TRUE(is_stop(h.command(8)));
    hal::StatusData s;
    h.controller->fill_status(s);
    EXPECT_TRUE(s.failsafe_active);
    EXPECT_NE(std::strstr(s.failsafe_reason.data(), c.words), nullptr) << s.failsafe_reason.data();
    EXPECT_EQ(h.controller->monitor().count(c.input, c.fault), 1u);
    if (c.input == Input::kCamera) {
      EXPECT_EQ(h.controller->summary().forwards, forwards) << "a bad frame reached the CNN";
    }
    // Fresh valid data again: it resumes within the next two ticks (a camera fault clears on
    // the next frame, at most two ticks away).
    h.run(3);
    EXPECT_FALSE(h.command(10).stop);
  }
}

TEST(Controller, APaddedFrameIsReadAsItsPixels) {
  // The same frames with 16 bytes of padding after each row: every network (the forward, the
  // learner's training sample) must see exactly the pixels of the packed frames.
  auto config = Harness::default_config();
  config.mode = Mode::kTrainCnn;  // the CNN drives: its predictions reach the drive commands
  Harness packed(config);
  Harness padded(config);
  padded.script = [](int k, Inputs& in) {
    in.frame_data = frame_at(k * kPeriod, kSide, kSide, k, /*pad=*/16);
  };
  packed.run(40);
  padded.run(40);
  ASSERT_EQ(padded.fake.telemetry.activations.size(), 20u) << "the monitor accepts padded rows";
  ASSERT_EQ(packed.fake.telemetry.activations.size(), 20u);
  for (std::size_t i = 0; i < 20; ++i) {
    const auto& a = packed.fake.telemetry.activations[i];
    const auto& b = padded.fake.telemetry.activations[i];
    for (std::size_t c = 0; c < 8; ++c) EXPECT_EQ(a.predicted[c], b.predicted[c]) << i << " " << c;
    EXPECT_EQ(a.loss, b.loss) << i;
  }
  EXPECT_EQ(padded.learner->stats().samples, 4u);
  EXPECT_EQ(packed.learner->stats().last_loss, padded.learner->stats().last_loss);
  EXPECT_EQ(packed.controller->summary().drive_digest, padded.controller->summary().drive_digest);
}

TEST(Controller, LostLinkStopsTheRobotAndSaysSo) {
  Harness h;
  h.script = [&](int k, Inputs&) {
    h.fake.link.value = k >= 5 && k < 10 ? hal::LinkState::kLost : hal::LinkState::kConnected;
  };
  h.run(12);
  EXPECT_FALSE(h.command(4).stop);
  EXPECT_TRUE(h.command(5).stop);
  EXPECT_TRUE(h.command(9).stop);
  EXPECT_FALSE(h.command(10).stop);
  EXPECT_EQ(h.controller->monitor().count(Input::kLink, Fault::kLinkLost), 1u);
}

TEST(Controller, TrainsAtTheTrainingRateOnFramesWithLabels) {
  Harness h;
  h.run(40);  // 2 s at 20 Hz, frames at 10 Hz
  const auto& s = h.controller->summary();
  EXPECT_EQ(s.frames, 20u);
  EXPECT_EQ(s.forwards, 20u);
  EXPECT_EQ(s.training_samples, 4u);  // at 0, 0.5, 1.0, 1.5 s
  EXPECT_EQ(h.learner->stats().samples, 4u);
  EXPECT_EQ(h.learner->master().train_steps(), 8u);  // two passes per sample
  // Activations for every frame, with the labels of the scan: 5 m all round -> 4/25.
  ASSERT_EQ(h.fake.telemetry.activations.size(), 20u);
  const hal::ActivationsData& a = h.fake.telemetry.activations.back();
  EXPECT_EQ(a.count, 8);
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(a.target[static_cast<std::size_t>(i)], 0.16f, 1e-6f);
  EXPECT_TRUE(std::isfinite(a.loss));
  // Status once a second: at 0 and 1 s.
  EXPECT_EQ(h.fake.telemetry.statuses.size(), 2u);
  EXPECT_EQ(h.fake.telemetry.statuses.back().stage_count, fw::control::kStageCount);
}

TEST(Controller, TestModeNeitherTrainsNorLetsTheLaserDecide) {
  auto config = Harness::default_config();
  config.mode = Mode::kTest;
  Harness clear(config);
  Harness walled(config);
  walled.script = [](int k, Inputs& in) { in.scan_data = scan_at(k * kPeriod, 0.6f, 0.6f); };
  clear.run(30);
  walled.run(30);
  EXPECT_EQ(clear.learner->stats().samples, 0u);
  EXPECT_EQ(walled.learner->stats().samples, 0u);
  for (int k = 0; k < 30; ++k) {
    EXPECT_EQ(clear.command(k).linear_mps, walled.command(k).linear_mps) << k;
    EXPECT_EQ(clear.command(k).angular_rps, walled.command(k).angular_rps) << k;
  }
  // The laser still scores: the walled run's labels are saturated.
  EXPECT_NEAR(walled.fake.telemetry.activations.back().target[0], 1.0f, 1e-6f);
}

TEST(Controller, TrainCnnModeHandsOverToTheSafetyLayerNearAWall) {
  auto config = Harness::default_config();
  config.mode = Mode::kTrainCnn;
  Harness h(config);
  h.script = [](int k, Inputs& in) {
    if (k >= 10 && k < 12) in.scan_data = scan_at(k * kPeriod, 5.0f, 0.3f);  // about to touch
  };
  h.run(60);
  EXPECT_GE(h.controller->summary().interventions, 1u);
  bool reversed = false;
  for (int k = 10; k < 60; ++k) reversed = reversed || h.command(k).linear_mps < 0.0;
  EXPECT_TRUE(reversed) << "the safety layer should back off";
  EXPECT_GT(h.learner->stats().samples, 0u) << "train-cnn still trains";
}

TEST(Controller, Int8InferenceFollowsTheFloatNetwork) {
  Harness f;
  Harness q(Harness::default_config(), /*int8=*/true);
  f.run(40);
  q.run(40);
  const auto& a = f.fake.telemetry.activations.back();
  const auto& b = q.fake.telemetry.activations.back();
  for (int i = 0; i < 8; ++i) {
    EXPECT_NEAR(a.predicted[static_cast<std::size_t>(i)], b.predicted[static_cast<std::size_t>(i)],
                0.02f);
  }
}

TEST(Controller, FollowsALockstepSimulationThatRestarted) {
  Harness h;
  h.fake.clock.restart_at_ns = 20 * kPeriod;  // after 20 ticks the simulation starts again
  h.run(30);
  EXPECT_EQ(h.controller->summary().clock_restarts, 1u);
  ASSERT_EQ(h.fake.drive.commands.size(), 30u);
  EXPECT_EQ(h.command(19).stamp_ns, 19 * kPeriod);
  EXPECT_EQ(h.command(20).stamp_ns, 0) << "the first answer after the restart is for tick 0";
  EXPECT_EQ(h.command(29).stamp_ns, 9 * kPeriod);
  EXPECT_EQ(h.controller->loop_stats().overruns(), 0u);
}

TEST(Controller, ARunIsReproducible) {
  auto run_once = [] {
    auto config = Harness::default_config();
    config.seed = 9;
    Harness h(config);
    h.script = [](int k, Inputs& in) {
      in.scan_data = scan_at(k * kPeriod, 5.0f, (k / 7) % 2 ? 1.0f : 5.0f);
    };
    h.run(60);
    return h.controller->summary().drive_digest;
  };
  EXPECT_EQ(run_once(), run_once());
}

}  // namespace
}  // namespace bcnav::test
