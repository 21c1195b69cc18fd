// ReplayTimeline: offsets from the first time, out-of-order samples due at once, and a clock
// that went back by more than the restart threshold continuing the time line.
#include <gtest/gtest.h>

#include <cstdint>

#include "hal/replay/replay_timeline.hpp"

namespace bcnav::hal::replay {
namespace {

constexpr std::int64_t kS = 1'000'000'000;

TEST(ReplayTimeline, OffsetsAreFromTheFirstTime) {
  ReplayTimeline line(2 * kS);
  EXPECT_EQ(line.offset_ns(5 * kS), 0);
  EXPECT_EQ(line.offset_ns(5 * kS + 50'000'000), 50'000'000);
  EXPECT_EQ(line.offset_ns(9 * kS), 4 * kS);
  EXPECT_EQ(line.restarts(), 0u);
}

TEST(ReplayTimeline, ASampleSlightlyOutOfOrderIsDueAtItsTimeAndNeverBeforeTheStart) {
  ReplayTimeline line(2 * kS);
  EXPECT_EQ(line.offset_ns(10 * kS), 0);
  EXPECT_EQ(line.offset_ns(11 * kS), kS);
  EXPECT_EQ(line.offset_ns(10 * kS + 500'000'000), 500'000'000);  // behind, within 2 s
  EXPECT_EQ(line.offset_ns(9 * kS), 0);  // older than the first: at the start, not before
  EXPECT_EQ(line.restarts(), 0u);
  EXPECT_EQ(line.offset_ns(12 * kS), 2 * kS);  // the time line was not moved by them
}

TEST(ReplayTimeline, AClockThatStartedAgainContinuesWhereItLeftOff) {
  // A lockstep simulation that ran 30 s and restarted: stamps from 0 again.
  ReplayTimeline line(2 * kS);
  EXPECT_EQ(line.offset_ns(0), 0);
  EXPECT_EQ(line.offset_ns(30 * kS), 30 * kS);
  EXPECT_EQ(line.offset_ns(0), 30 * kS);
  EXPECT_EQ(line.offset_ns(kS), 31 * kS);
  EXPECT_EQ(line.restarts(), 1u);
  EXPECT_EQ(line.offset_ns(5 * kS), 35 * kS);
}

TEST(ReplayTimeline, TheDefaultNeverRestarts) {
  ReplayTimeline line;  // log time: steps back are reordering, however large
  EXPECT_EQ(line.offset_ns(100 * kS), 0);
  EXPECT_EQ(line.offset_ns(200 * kS), 100 * kS);
  EXPECT_EQ(line.offset_ns(150 * kS), 50 * kS);
  EXPECT_EQ(line.restarts(), 0u);
}

TEST(ReplayTimeline, ClockNames) {
  EXPECT_EQ(parse_replay_clock("log"), ReplayClock::kLog);
  EXPECT_EQ(parse_replay_clock("stamp"), ReplayClock::kStamp);
  EXPECT_FALSE(parse_replay_clock("sim").has_value());
}

}  // namespace
}  // namespace bcnav::hal::replay
