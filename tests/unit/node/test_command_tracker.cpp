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

// A second controller on the domain: the first one's session owns the drive.
constexpr std::int64_t kMs = 1'000'000;

TEST(CommandTracker, ASecondControllerIsRefusedWhileTheFirstDrives) {
  CommandTracker t(500 * kMs);
  ASSERT_EQ(t.on_realtime(cmd(0, 0, 7), {.now_ns = 0, .writers = 2}), CommandVerdict::kAccepted);
  EXPECT_EQ(t.on_realtime(cmd(0, 0, 9), {.now_ns = 10 * kMs, .writers = 2}),
            CommandVerdict::kForeign);
  EXPECT_EQ(t.take_foreign_event(), 9u) << "said once";
  EXPECT_EQ(t.on_realtime(cmd(1, 0, 9), {.now_ns = 20 * kMs, .writers = 2}),
            CommandVerdict::kForeign);
  EXPECT_EQ(t.take_foreign_event(), 0u);
  // The owner goes on, its sequence undisturbed by the other's samples.
  EXPECT_EQ(t.on_realtime(cmd(1, 0, 7), {.now_ns = 50 * kMs, .writers = 2}),
            CommandVerdict::kAccepted);
  EXPECT_EQ(t.stats().foreign, 2u);
  EXPECT_EQ(t.stats().peer_resets, 0u);
  EXPECT_EQ(t.stats().lost, 0u);
  EXPECT_EQ(t.owner(), 7u);
  EXPECT_FALSE(t.take_reset_event());
}

TEST(CommandTracker, ANewcomerTakesOverWhenTheOwnerIsQuietOrGone) {
  CommandTracker t(500 * kMs);
  ASSERT_EQ(t.on_realtime(cmd(0, 0, 7), {.now_ns = 0, .writers = 2}), CommandVerdict::kAccepted);
  // Quiet for longer than the takeover time, its writer still matched (a killed process whose
  // endpoints have not timed out yet).
  EXPECT_EQ(t.on_realtime(cmd(0, 0, 9), {.now_ns = 600 * kMs, .writers = 2}),
            CommandVerdict::kAccepted);
  EXPECT_EQ(t.owner(), 9u);
  EXPECT_TRUE(t.take_reset_event());
  // The old one is the foreigner now.
  EXPECT_EQ(t.on_realtime(cmd(1, 0, 7), {.now_ns = 610 * kMs, .writers = 2}),
            CommandVerdict::kForeign);
  // Its writer unmatched: the only writer left takes over at once.
  EXPECT_EQ(t.on_realtime(cmd(5, 0, 11), {.now_ns = 620 * kMs, .writers = 1}),
            CommandVerdict::kAccepted);
  EXPECT_EQ(t.owner(), 11u);
  EXPECT_EQ(t.stats().peer_resets, 2u);
}

TEST(CommandTracker, InLockstepTheForeignAnswerDoesNotAnswerTheTick) {
  CommandTracker t(500 * kMs);
  ASSERT_EQ(t.on_lockstep(cmd(0, 0, 7), 0, false, {.now_ns = 0, .writers = 2}),
            CommandVerdict::kAccepted);
  EXPECT_EQ(t.on_lockstep(cmd(0, 1, 9), 1, false, {.now_ns = 5 * kMs, .writers = 2}),
            CommandVerdict::kForeign);
  EXPECT_EQ(t.on_lockstep(cmd(1, 1, 7), 1, false, {.now_ns = 6 * kMs, .writers = 2}),
            CommandVerdict::kAccepted);
  EXPECT_EQ(t.stats().accepted, 2u);
  EXPECT_EQ(t.stats().duplicates, 0u);
}

}  // namespace
}  // namespace bcnav::sim
