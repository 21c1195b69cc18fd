// The rate loop against the host's clock: 100 Hz for 2 s on hal::RealtimeClock. The only
// speed requirement is the spec's: the mean period within 2% of 10 ms. Jitter is printed, and
// checked only for sanity - this runs on a shared 2-core VM.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstdio>

#include "firmware_like/control/rate_loop.hpp"
#include "firmware_like/control/stage_stats.hpp"
#include "hal/common/clocks.hpp"
#include "hal/common/monotonic.hpp"

namespace bcnav::fw::control {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kPeriod = 10 * kMs;

// Busy work of about `ns` (a stage that computes rather than sleeps).
void spin_for(hal::Clock& clock, std::int64_t ns) {
  const std::int64_t end = clock.elapsed_ns() + ns;
  while (clock.elapsed_ns() < end) {
  }
}

TEST(ControlLoopTiming, HundredHertzForTwoSeconds) {
  hal::RealtimeClock clock;
  RateLoop loop(clock, kPeriod);
  const int work = loop.add_stage("work");
  ASSERT_EQ(work, 0);
  constexpr std::uint64_t kDeadlines = 200;

  loop.start(clock.now_ns() + kPeriod);
  std::int64_t first_start = 0;
  std::int64_t last_start = 0;
  std::uint64_t first_index = 0;
  std::uint64_t last_index = 0;
  while (loop.tick_index() < kDeadlines) {
    ASSERT_EQ(loop.wait(), hal::Wake::kReached);
    const std::int64_t now = clock.now_ns();
    if (loop.ticks() == 1) {
      first_start = now;
      first_index = loop.tick_index();
    }
    last_start = now;
    last_index = loop.tick_index();
    loop.begin_stage(0);
    spin_for(clock, 1 * kMs);
    loop.end_stage(0);
    loop.finish();
    // No cycle lost uncounted: after finish() the clock stands between the previous deadline
    // and the current one, and every deadline passed was either run or counted as skipped.
    const std::int64_t after = clock.now_ns();
    EXPECT_LE(after, loop.deadline_ns());
    EXPECT_GE(after, loop.deadline_ns() - kPeriod);
    EXPECT_EQ(loop.ticks() + loop.skipped_cycles(), loop.tick_index());
  }

  std::array<char, 2048> table{};
  format_table(loop.stats(), table);
  std::printf("%s", table.data());

  ASSERT_GT(last_index, first_index);
  const double mean_period =
      static_cast<double>(last_start - first_start) / static_cast<double>(last_index - first_index);
  std::printf("mean period %.4f ms over %llu deadlines (%llu ticks, %llu overruns, %llu skipped)\n",
              mean_period / 1e6, static_cast<unsigned long long>(last_index - first_index),
              static_cast<unsigned long long>(loop.ticks()),
              static_cast<unsigned long long>(loop.overruns()),
              static_cast<unsigned long long>(loop.skipped_cycles()));
  EXPECT_NEAR(mean_period, static_cast<double>(kPeriod), 0.02 * static_cast<double>(kPeriod));
  EXPECT_EQ(loop.ticks() + loop.skipped_cycles(), kDeadlines);
  EXPECT_EQ(loop.stats().stage(0).us.count(), loop.ticks());
  // clock_nanosleep(TIMER_ABSTIME) never returns before the deadline.
  EXPECT_GE(loop.stats().jitter().us.min(), 0.0);
  // Wide band: most ticks must run, whatever the machine does.
  EXPECT_GE(loop.ticks(), kDeadlines / 2);
}

TEST(ControlLoopTiming, SlowTickSkipsAndStaysOnTheGrid) {
  hal::RealtimeClock clock;
  RateLoop loop(clock, kPeriod);
  loop.start(clock.now_ns() + kPeriod);
  for (int i = 0; i < 30; ++i) {
    ASSERT_EQ(loop.wait(), hal::Wake::kReached);
    if (i == 10) hal::sleep_until_monotonic_ns(loop.deadline_ns() + 25 * kMs);  // 2.5 periods
    loop.finish();
    // Absolute deadlines: always start + n * period, whatever overran.
    EXPECT_EQ(loop.deadline_ns(),
              loop.start_ns() + static_cast<std::int64_t>(loop.tick_index()) * kPeriod);
  }
  std::printf("overruns %llu, skipped %llu\n", static_cast<unsigned long long>(loop.overruns()),
              static_cast<unsigned long long>(loop.skipped_cycles()));
  EXPECT_GE(loop.overruns(), 1u);
  EXPECT_GE(loop.skipped_cycles(), 2u);  // more only if the host was late as well
  EXPECT_EQ(loop.ticks(), 30u);
  EXPECT_EQ(loop.ticks() + loop.skipped_cycles(), loop.tick_index());
}

}  // namespace
}  // namespace bcnav::fw::control
