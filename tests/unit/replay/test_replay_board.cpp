// The replay board over in-memory recordings: ticks rebuilt with exactly their samples, the
// drive comparison, resent ticks, bad recordings, and the end of the recording.
#include <gtest/gtest.h>

#include <chrono>
#include <memory>

#include "hal/replay/replay_board.hpp"
#include "tests/unit/replay/fake_controller.hpp"
#include "tests/unit/replay/recording_builder.hpp"

namespace bcnav {
namespace {

using hal::replay::MemorySource;
using hal::replay::ReplayBoard;
using hal::replay::ReplayBoardResult;
using test::RecordingBuilder;
using test::RecordingSpec;

struct Replayed {
  test::FakeRun run;
  ReplayBoardResult result;
};

Replayed replay_source(std::unique_ptr<MemorySource> source) {
  // Generous patience: a timeout would mean the board lost a tick, which the test reports.
  ReplayBoard board(std::move(source), {.patience = std::chrono::milliseconds(5000)});
  hal::Board b = board.board();
  Replayed r;
  r.run = test::run_fake_controller(b);
  r.result = board.result();
  return r;
}

Replayed replay_spec(const RecordingSpec& spec) {
  auto source = std::make_unique<MemorySource>("mem.mcap");
  RecordingBuilder(*source).run(spec);
  return replay_source(std::move(source));
}

TEST(ReplayBoard, EachTickGetsExactlyItsSamples) {
  const Replayed r = replay_spec({.ticks = 12, .contact_tick = 5});
  ASSERT_FALSE(r.result.error) << *r.result.error;
  EXPECT_FALSE(r.run.timed_out);
  ASSERT_EQ(r.run.ticks.size(), 12u);
  for (int k = 0; k < 12; ++k) {
    const test::SeenTick& t = r.run.ticks[k];
    const std::int64_t stamp = k * test::kPeriod;
    SCOPED_TRACE(k);
    EXPECT_EQ(t.now_ns, stamp);
    EXPECT_TRUE(t.scan);
    EXPECT_EQ(t.scan_stamp, stamp);
    EXPECT_TRUE(t.pose);
    EXPECT_EQ(t.pose_stamp, stamp);
    // The camera every other tick, and nothing new in between.
    EXPECT_EQ(t.camera, k % 2 == 0);
    if (k % 2 == 0) {
      EXPECT_EQ(t.camera_stamp, stamp);
    }
    // The contact arrives with tick 5 and not before.
    EXPECT_EQ(t.contact, k == 5);
    EXPECT_EQ(t.contacts_total, k >= 5 ? 1u : 0u);
  }
  EXPECT_TRUE(r.run.ticks[5].touching);
}

TEST(ReplayBoard, IdenticalCommandsHaveNoDivergence) {
  const Replayed r = replay_spec({.ticks = 12});
  ASSERT_FALSE(r.result.error) << *r.result.error;
  EXPECT_TRUE(r.result.finished);
  EXPECT_EQ(r.result.report.ticks, 12u);
  EXPECT_EQ(r.result.report.compared, 12u);
  EXPECT_EQ(r.result.report.divergences, 0u);
  EXPECT_EQ(r.result.report.without_recorded, 0u);
  EXPECT_EQ(r.result.report.unanswered, 0u);
  EXPECT_FALSE(r.result.report.first);
  EXPECT_EQ(r.result.report.line(), "replay: 12 ticks, 12 commands compared, 0 divergences");
}

TEST(ReplayBoard, ChangedAngularRateAtTick7IsReportedWithBothValues) {
  auto source = std::make_unique<MemorySource>("mem.mcap");
  RecordingBuilder rec(*source);
  for (int k = 0; k < 12; ++k) {
    rec.scan(k);
    rec.pose(k);
    if (k % 2 == 0) rec.camera(k);
    rec.tick(k,
             msg::PUBLISHED_SCAN | msg::PUBLISHED_POSE | (k % 2 == 0 ? msg::PUBLISHED_CAMERA : 0));
    // The recorded controller turned one ulp slower at tick 7 (and 0.25 slower at tick 9).
    double angular = test::scan_value(k);
    if (k == 7) angular = std::nextafter(angular, 0.0);
    if (k == 9) angular -= 0.25;
    rec.drive(k, test::pose_value(k), angular);
  }
  const Replayed r = replay_source(std::move(source));
  ASSERT_FALSE(r.result.error) << *r.result.error;
  const auto& rep = r.result.report;
  EXPECT_EQ(rep.compared, 12u);
  EXPECT_EQ(rep.divergences, 2u);
  ASSERT_TRUE(rep.first);
  EXPECT_EQ(rep.first->tick, 7u);
  EXPECT_EQ(rep.first->field, "angular_rps");
  EXPECT_EQ(rep.first->recorded, std::nextafter(7.5, 0.0));
  EXPECT_EQ(rep.first->replayed, 7.5);
  EXPECT_EQ(rep.line(),
            "replay: first divergence at tick 7: angular_rps recorded 7.4999999999999991 "
            "replayed 7.5 (12 ticks, 12 commands compared, 2 divergences)");
}

TEST(ReplayBoard, ResentSimTickIsNotANewTick) {
  auto source = std::make_unique<MemorySource>("mem.mcap");
  RecordingBuilder rec(*source);
  for (int k = 0; k < 6; ++k) {
    rec.scan(k);
    rec.pose(k);
    if (k == 3) rec.contact(k, 1);
    const std::uint8_t published =
        msg::PUBLISHED_SCAN | msg::PUBLISHED_POSE | (k == 3 ? msg::PUBLISHED_CONTACT : 0);
    rec.tick(k, published);
    if (k == 3) {
      // The simulation waited and resent tick 3: scan, pose and the SimTick again, no contact.
      rec.scan(k);
      rec.pose(k);
      rec.tick(k, published);
    }
    rec.drive(k, test::pose_value(k), test::scan_value(k));
  }
  const Replayed r = replay_source(std::move(source));
  ASSERT_FALSE(r.result.error) << *r.result.error;
  ASSERT_EQ(r.run.ticks.size(), 6u);
  EXPECT_EQ(r.result.repeated_ticks, 1u);
  EXPECT_EQ(r.result.report.ticks, 6u);
  EXPECT_EQ(r.result.report.compared, 6u);
  EXPECT_EQ(r.result.report.divergences, 0u);
  EXPECT_EQ(r.result.report.extra_answers, 0u);
  EXPECT_EQ(r.run.ticks[3].contacts_total, 1u);
  EXPECT_EQ(r.run.ticks[4].now_ns, 4 * test::kPeriod);
}

TEST(ReplayBoard, SampleRecordedAfterItsSimTickStillBelongsToThatTick) {
  auto source = std::make_unique<MemorySource>("mem.mcap");
  RecordingBuilder rec(*source);
  for (int k = 0; k < 4; ++k) {
    rec.scan(k);
    rec.tick(k, msg::PUBLISHED_SCAN | msg::PUBLISHED_POSE);  // the pose comes after its tick
    rec.pose(k);
    rec.drive(k, test::pose_value(k), test::scan_value(k));
  }
  const Replayed r = replay_source(std::move(source));
  ASSERT_FALSE(r.result.error) << *r.result.error;
  ASSERT_EQ(r.run.ticks.size(), 4u);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(r.run.ticks[k].pose_stamp, k * test::kPeriod);
  EXPECT_EQ(r.result.report.divergences, 0u);
  EXPECT_EQ(r.result.incomplete_ticks, 0u);
}

TEST(ReplayBoard, RecordingEndStopsTheClockAndCountsTicksWithoutRecordedCommand) {
  auto source = std::make_unique<MemorySource>("mem.mcap");
  RecordingBuilder rec(*source);
  RecordingSpec spec{.ticks = 5};
  rec.run(spec);
  // The recorder stopped after tick 5's SimTick, before the controller's answer.
  rec.scan(5);
  rec.pose(5);
  rec.tick(5, msg::PUBLISHED_SCAN | msg::PUBLISHED_POSE);
  const Replayed r = replay_source(std::move(source));
  ASSERT_FALSE(r.result.error) << *r.result.error;
  EXPECT_FALSE(r.run.timed_out);  // kStopped, not a timeout, after the last tick
  EXPECT_EQ(r.run.ticks.size(), 6u);
  EXPECT_TRUE(r.result.finished);
  EXPECT_EQ(r.result.report.ticks, 6u);
  EXPECT_EQ(r.result.report.compared, 5u);
  EXPECT_EQ(r.result.report.without_recorded, 1u);
  EXPECT_EQ(r.result.report.divergences, 0u);
}

TEST(ReplayBoard, MissingScanTopicIsAClearError) {
  // The tick lists the scan (its published bits), but no scan was ever recorded.
  auto source = std::make_unique<MemorySource>("mem.mcap");
  RecordingBuilder rec(*source);
  rec.pose(0);
  rec.tick(0, msg::PUBLISHED_SCAN | msg::PUBLISHED_POSE);
  rec.pose(1);
  rec.tick(1, msg::PUBLISHED_SCAN | msg::PUBLISHED_POSE);
  const Replayed m = replay_source(std::move(source));
  ASSERT_TRUE(m.result.error);
  EXPECT_NE(m.result.error->find("mem.mcap"), std::string::npos) << *m.result.error;
  EXPECT_NE(m.result.error->find("lists bcnav/scan"), std::string::npos) << *m.result.error;
  EXPECT_NE(m.result.error->find("tick 0"), std::string::npos) << *m.result.error;
  EXPECT_TRUE(m.run.ticks.empty());
  EXPECT_FALSE(m.run.timed_out);
  EXPECT_FALSE(m.result.finished);
}

TEST(ReplayBoard, RecordingWithoutClockIsAClearError) {
  const Replayed r = replay_spec({.ticks = 4, .with_clock = false});
  ASSERT_TRUE(r.result.error);
  EXPECT_NE(r.result.error->find("mem.mcap has no bcnav/clock"), std::string::npos)
      << *r.result.error;
  EXPECT_NE(r.result.error->find("bcnav/scan"), std::string::npos) << *r.result.error;
  EXPECT_TRUE(r.run.ticks.empty());
  EXPECT_FALSE(r.run.timed_out);
}

TEST(ReplayBoard, TruncatedMessageNamesTopicAndIndex) {
  auto source = std::make_unique<MemorySource>("mem.mcap");
  RecordingBuilder rec(*source);
  rec.run({.ticks = 3});
  std::vector<std::uint8_t> bytes = test::to_cdr<msg::LaserScanPubSubType>(msg::LaserScan{});
  bytes.resize(40);  // the header and a few fields, then nothing
  const std::size_t index = source->size();
  rec.raw("bcnav/scan", "bcnav::msg::LaserScan", bytes);
  rec.run({.ticks = 1});
  const Replayed r = replay_source(std::move(source));
  ASSERT_TRUE(r.result.error);
  const std::string& e = *r.result.error;
  EXPECT_NE(e.find("mem.mcap"), std::string::npos) << e;
  EXPECT_NE(e.find("topic bcnav/scan message #" + std::to_string(index)), std::string::npos) << e;
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
  // What came before the bad message was replayed; then the clock stopped, no hang.
  EXPECT_EQ(r.run.ticks.size(), 3u);
  EXPECT_FALSE(r.run.timed_out);
}

TEST(ReplayBoard, TooShortAndWrongTypeAreErrors) {
  {
    auto source = std::make_unique<MemorySource>("mem.mcap");
    RecordingBuilder rec(*source);
    rec.raw("bcnav/clock", "bcnav::msg::SimTick", {0, 1});
    const Replayed r = replay_source(std::move(source));
    ASSERT_TRUE(r.result.error);
    EXPECT_NE(r.result.error->find("4-byte CDR encapsulation"), std::string::npos)
        << *r.result.error;
  }
  {
    auto source = std::make_unique<MemorySource>("mem.mcap");
    RecordingBuilder rec(*source);
    rec.raw("bcnav/scan", "bcnav::msg::Pose2D", test::to_cdr<msg::Pose2DPubSubType>({}));
    const Replayed r = replay_source(std::move(source));
    ASSERT_TRUE(r.result.error);
    EXPECT_NE(r.result.error->find("topic bcnav/scan carries type bcnav::msg::Pose2D"),
              std::string::npos)
        << *r.result.error;
  }
}

TEST(ReplayBoard, StopWhileTheControllerIsAwayEndsTheReader) {
  auto source = std::make_unique<MemorySource>("mem.mcap");
  RecordingBuilder(*source).run({.ticks = 10});
  ReplayBoard board(std::move(source));
  hal::Board b = board.board();
  ASSERT_EQ(b.clock.sleep_until(0), hal::Wake::kReached);
  // Nobody answers tick 0: the reader waits for it; stop() must still end it.
  board.stop();
  const ReplayBoardResult r = board.result();
  EXPECT_FALSE(r.finished);
  EXPECT_EQ(r.report.ticks, 1u);
  EXPECT_EQ(r.report.unanswered, 1u);
  EXPECT_EQ(b.clock.sleep_until(1), hal::Wake::kStopped);
}

}  // namespace
}  // namespace bcnav
