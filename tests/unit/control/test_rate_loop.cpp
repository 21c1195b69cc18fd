#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "firmware_like/control/rate_loop.hpp"
#include "tests/unit/control/fake_clock.hpp"

namespace bcnav::fw::control {
namespace {

constexpr std::int64_t kUs = 1000;
constexpr std::int64_t kMs = 1000 * kUs;
constexpr std::int64_t kPeriod = 10 * kMs;
constexpr std::int64_t kStart = 100 * kMs;

// Runs one tick whose work takes `work_ns` of clock time; returns the deadline it ran for.
std::int64_t tick(RateLoop& loop, test::FakeClock& clock, std::int64_t work_ns) {
  EXPECT_EQ(loop.wait(), hal::Wake::kReached);
  const std::int64_t deadline = loop.deadline_ns();
  clock.advance(work_ns);
  loop.finish();
  return deadline;
}

TEST(RateLoop, OnTimeTicksFollowTheGrid) {
  test::FakeClock clock;
  RateLoop loop(clock, kPeriod);
  loop.start(kStart);
  for (std::int64_t n = 0; n < 50; ++n) {
    EXPECT_EQ(tick(loop, clock, 3 * kMs), kStart + n * kPeriod);
    EXPECT_EQ(loop.last_jitter_ns(), 0);
  }
  EXPECT_EQ(loop.ticks(), 50u);
  EXPECT_EQ(loop.tick_index(), 50u);
  EXPECT_EQ(loop.overruns(), 0u);
  EXPECT_EQ(loop.skipped_cycles(), 0u);
}

TEST(RateLoop, SlowStageOverrunsAndSkipsWithoutDrift) {
  test::FakeClock clock;
  RateLoop loop(clock, kPeriod);
  loop.start(kStart);
  EXPECT_EQ(tick(loop, clock, 1 * kMs), kStart);                    // deadline 0
  EXPECT_EQ(tick(loop, clock, 5 * kPeriod / 2), kStart + kPeriod);  // 1: ends at 3.5 periods
  // Deadlines 2 and 3 have passed: one overrun, two skipped, next is deadline 4.
  EXPECT_EQ(loop.overruns(), 1u);
  EXPECT_EQ(loop.skipped_cycles(), 2u);
  EXPECT_EQ(loop.tick_index(), 4u);
  EXPECT_EQ(loop.deadline_ns(), kStart + 4 * kPeriod);
  // It starts on time (the missed ones are not run back to back) and stays on the grid.
  for (std::int64_t n = 4; n < 20; ++n) {
    EXPECT_EQ(tick(loop, clock, 2 * kMs), kStart + n * kPeriod);
    EXPECT_EQ(loop.last_jitter_ns(), 0);
  }
  EXPECT_EQ(loop.overruns(), 1u);
  EXPECT_EQ(loop.skipped_cycles(), 2u);
  EXPECT_EQ(loop.ticks() + loop.skipped_cycles(), loop.tick_index());
}

TEST(RateLoop, OverrunEdges) {
  test::FakeClock clock;
  RateLoop loop(clock, kPeriod);
  loop.start(kStart);
  tick(loop, clock, kPeriod);  // ends exactly at the next deadline: on time
  EXPECT_EQ(loop.overruns(), 0u);
  EXPECT_EQ(loop.tick_index(), 1u);
  tick(loop, clock, kPeriod + 1);  // 1 ns past: overrun, that deadline is skipped
  EXPECT_EQ(loop.overruns(), 1u);
  EXPECT_EQ(loop.skipped_cycles(), 1u);
  EXPECT_EQ(loop.tick_index(), 3u);
  tick(loop, clock, 3 * kPeriod / 2);  // 1.5 periods: one skipped
  EXPECT_EQ(loop.overruns(), 2u);
  EXPECT_EQ(loop.skipped_cycles(), 2u);
  EXPECT_EQ(loop.tick_index(), 5u);
  EXPECT_EQ(loop.deadline_ns(), kStart + 5 * kPeriod);
}

TEST(RateLoop, ScriptedWakeDelaysGiveExactJitter) {
  test::FakeClock clock;
  RateLoop loop(clock, kPeriod);
  loop.start(kStart);
  // 0, 200, 400, 600, 800 us late: mean 400 us, population variance
  // (400^2 + 200^2 + 0 + 200^2 + 400^2) / 5 = 80000 us^2, max 800 us.
  clock.script_wake_delays({0, 200 * kUs, 400 * kUs, 600 * kUs, 800 * kUs});
  for (int i = 0; i < 5; ++i) tick(loop, clock, 1 * kMs);
  const RunningStats& j = loop.stats().jitter().us;
  EXPECT_EQ(j.count(), 5u);
  EXPECT_DOUBLE_EQ(j.mean(), 400.0);
  EXPECT_DOUBLE_EQ(j.stddev(), std::sqrt(80000.0));
  EXPECT_DOUBLE_EQ(j.max(), 800.0);
  EXPECT_DOUBLE_EQ(j.min(), 0.0);
  EXPECT_EQ(loop.overruns(), 0u);  // late starts that still finish in time are not overruns
  EXPECT_EQ(loop.stats().jitter().histogram.count(), 5u);
}

TEST(RateLoop, LateWakeThatEatsThePeriodIsAnOverrun) {
  test::FakeClock clock;
  RateLoop loop(clock, kPeriod);
  loop.start(kStart);
  clock.script_wake_delays({15 * kMs});
  tick(loop, clock, 1 * kMs);  // starts 15 ms late, ends at 1.6 periods
  EXPECT_EQ(loop.last_jitter_ns(), 15 * kMs);
  EXPECT_EQ(loop.overruns(), 1u);
  EXPECT_EQ(loop.skipped_cycles(), 1u);
  EXPECT_EQ(tick(loop, clock, 1 * kMs), kStart + 2 * kPeriod);
}

TEST(RateLoop, TimedOutWaitsRetryTheSameDeadline) {
  test::FakeClock clock;
  RateLoop loop(clock, kPeriod);
  loop.start(kStart);
  tick(loop, clock, 1 * kMs);
  clock.script_timeouts(3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(loop.wait(), hal::Wake::kTimedOut);
    EXPECT_EQ(loop.deadline_ns(), kStart + kPeriod);
  }
  EXPECT_EQ(loop.wait(), hal::Wake::kReached);
  EXPECT_EQ(loop.deadline_ns(), kStart + kPeriod);
  loop.finish();
  EXPECT_EQ(loop.timeouts(), 3u);
  EXPECT_EQ(loop.ticks(), 2u);
  EXPECT_EQ(loop.overruns(), 0u);
  EXPECT_EQ(loop.skipped_cycles(), 0u);
  EXPECT_EQ(loop.stats().jitter().us.count(), 2u);  // timeouts record no jitter
}

TEST(RateLoop, LockstepNeverOverrunsAndAnswersEveryTick) {
  test::FakeClock clock(0, /*lockstep=*/true);
  RateLoop loop(clock, kPeriod);
  loop.start(kStart);
  for (std::int64_t n = 0; n < 5; ++n) {
    EXPECT_EQ(tick(loop, clock, 5 * kPeriod / 2), kStart + n * kPeriod);
  }
  EXPECT_EQ(loop.overruns(), 0u);
  EXPECT_EQ(loop.skipped_cycles(), 0u);
  EXPECT_EQ(loop.ticks(), 5u);
}

TEST(RateLoop, StoppedEndsWithoutCounting) {
  test::FakeClock clock;
  RateLoop loop(clock, kPeriod);
  loop.start(kStart);
  clock.stop();
  EXPECT_EQ(loop.wait(), hal::Wake::kStopped);
  EXPECT_EQ(loop.ticks(), 0u);
}

TEST(RateLoop, StagesAreTimedWithElapsed) {
  test::FakeClock clock;
  RateLoop loop(clock, kPeriod);
  const int sense = loop.add_stage("sense");
  const int act = loop.add_stage("act");
  ASSERT_EQ(sense, 0);
  ASSERT_EQ(act, 1);
  loop.start(kStart);
  for (int i = 0; i < 4; ++i) {
    ASSERT_EQ(loop.wait(), hal::Wake::kReached);
    loop.begin_stage(0);
    clock.advance(3 * kMs);
    loop.end_stage(0);
    {
      auto timer = loop.time_stage(1);
      clock.advance((i + 1) * 100 * kUs);
    }
    loop.finish();
  }
  EXPECT_EQ(loop.stats().stage(0).us.count(), 4u);
  EXPECT_DOUBLE_EQ(loop.stats().stage(0).us.mean(), 3000.0);
  EXPECT_DOUBLE_EQ(loop.stats().stage(1).us.mean(), 250.0);
  EXPECT_DOUBLE_EQ(loop.stats().stage(1).us.max(), 400.0);

  loop.start(kStart + kPeriod);  // a restart clears the numbers, not the names
  EXPECT_EQ(loop.ticks(), 0u);
  EXPECT_EQ(loop.stats().stage(0).us.count(), 0u);
  EXPECT_STREQ(loop.stats().stage_name(1), "act");
}

TEST(RateLoop, RejectsNonPositivePeriod) {
  test::FakeClock clock;
  EXPECT_THROW(RateLoop(clock, 0), std::invalid_argument);
}

}  // namespace
}  // namespace bcnav::fw::control
