// The simulation's bookkeeping of drive commands in lockstep and real time.
#include <gtest/gtest.h>

#include <limits>

#include "sim_backend/node/command_tracker.hpp"

namespace bcnav::sim {
namespace {

DriveInput cmd(std::uint64_t seq, std::uint64_t tick, std::uint32_t session = 7) {
  DriveInput c;
  c.seq = seq;
  c.answers_tick = tick;
  c.session = session;
  return c;
}

TEST(CommandTracker, AcceptsTheAnswerToTheCurrentTick) {
  CommandTracker t;
  EXPECT_EQ(t.on_lockstep(cmd(0, 0), 0, false), CommandVerdict::kAccepted);
  EXPECT_EQ(t.on_lockstep(cmd(1, 1), 1, false), CommandVerdict::kAccepted);
  EXPECT_EQ(t.stats().accepted, 2u);
  EXPECT_EQ(t.stats().duplicates + t.stats().stale + t.stats().future + t.stats().lost, 0u);
}

TEST(CommandTracker, SecondAnswerToTheSameTickIsADuplicate) {
  CommandTracker t;
  ASSERT_EQ(t.on_lockstep(cmd(0, 5), 5, false), CommandVerdict::kAccepted);
  EXPECT_EQ(t.on_lockstep(cmd(1, 5), 5, true), CommandVerdict::kDuplicate);
  EXPECT_EQ(t.stats().duplicates, 1u);
}

TEST(CommandTracker, RepeatedSampleIsADuplicate) {
  CommandTracker t;
  ASSERT_EQ(t.on_lockstep(cmd(3, 5), 5, false), CommandVerdict::kAccepted);
  EXPECT_EQ(t.on_lockstep(cmd(3, 6), 6, false), CommandVerdict::kDuplicate);
  EXPECT_EQ(t.stats().duplicates, 1u);
  EXPECT_EQ(t.stats().accepted, 1u);
}

TEST(CommandTracker, StaleAndFutureTicksAreRefused) {
  CommandTracker t;
  EXPECT_EQ(t.on_lockstep(cmd(0, 3), 4, false), CommandVerdict::kStale);
  EXPECT_EQ(t.on_lockstep(cmd(1, 9), 4, false), CommandVerdict::kFuture);
  EXPECT_EQ(t.stats().stale, 1u);
  EXPECT_EQ(t.stats().future, 1u);
  EXPECT_EQ(t.stats().accepted, 0u);
}

TEST(CommandTracker, CountsLostSamplesFromSequenceGaps) {
  CommandTracker t;
  t.on_lockstep(cmd(0, 0), 0, false);
  EXPECT_EQ(t.on_lockstep(cmd(4, 1), 1, false), CommandVerdict::kAccepted);
  EXPECT_EQ(t.stats().lost, 3u);
}

TEST(CommandTracker, DetectsAPeerRestart) {
  CommandTracker t;
  t.on_lockstep(cmd(0, 0, 7), 0, false);
  t.on_lockstep(cmd(1, 1, 7), 1, false);
  EXPECT_FALSE(t.take_reset_event());
  // A new controller: new session, its seq starts again at 0 - neither a duplicate nor a gap.
  EXPECT_EQ(t.on_lockstep(cmd(0, 2, 99), 2, false), CommandVerdict::kAccepted);
  EXPECT_EQ(t.stats().peer_resets, 1u);
  EXPECT_EQ(t.stats().duplicates, 0u);
  EXPECT_EQ(t.stats().lost, 0u);
  EXPECT_TRUE(t.take_reset_event());
  EXPECT_FALSE(t.take_reset_event());
}

TEST(CommandTracker, RealtimeAcceptsEveryNewSample) {
  CommandTracker t;
  EXPECT_EQ(t.on_realtime(cmd(0, 0)), CommandVerdict::kAccepted);
  EXPECT_EQ(t.on_realtime(cmd(0, 0)), CommandVerdict::kDuplicate);
  EXPECT_EQ(t.on_realtime(cmd(2, 0)), CommandVerdict::kAccepted);
  EXPECT_EQ(t.stats().lost, 1u);
}

}  // namespace
}  // namespace bcnav::sim

namespace bcnav::sim {
namespace {

TEST(CommandTracker, NonFiniteVelocitiesAreInvalid) {
  CommandTracker t;
  DriveInput c = cmd(0, 0);
  c.linear_mps = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(t.on_lockstep(c, 0, false), CommandVerdict::kInvalid);
  c = cmd(1, 1);
  c.angular_rps = std::numeric_limits<double>::infinity();
  EXPECT_EQ(t.on_realtime(c), CommandVerdict::kInvalid);
  EXPECT_EQ(t.stats().invalid, 2u);
  EXPECT_EQ(t.stats().accepted, 0u);
}

}  // namespace
}  // namespace bcnav::sim
