// After construction, every per-tick function of the control core allocates nothing: the
// scheduler with its stage timers, the statistics and their formatting, the input monitor on
// good and on bad inputs (whose reasons are formatted into fixed buffers), and the packing of a
// padded frame's rows.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>

#include "firmware_like/control/input_monitor.hpp"
#include "firmware_like/control/packed_rows.hpp"
#include "firmware_like/control/rate_loop.hpp"
#include "firmware_like/control/stage_stats.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/unit/control/fake_clock.hpp"

namespace bcnav::fw::control {
namespace {

TEST(ControlAlloc, PerTickFunctionsAllocateNothing) {
  constexpr std::int64_t kPeriod = 25'000'000;
  test::FakeClock clock;
  RateLoop loop(clock, kPeriod);
  loop.add_stage("sense");
  loop.add_stage("act");
  InputMonitor monitor{MonitorConfig{}};
  auto scan = std::make_unique<hal::ScanData>();
  auto image = std::make_unique<hal::ImageData>();
  auto padded = std::make_unique<hal::ImageData>();
  hal::PoseData pose;
  hal::StatusData status;
  std::array<char, 2048> table{};
  scan->count = 360;
  scan->angle_increment_rad = 0.01f;
  scan->range_max_m = 30.0f;
  image->width = image->height = 256;
  image->step_bytes = 768;
  image->encoding = hal::PixelEncoding::kRgb8;
  padded->width = padded->height = 128;
  padded->encoding = hal::PixelEncoding::kRgb8;

  const std::size_t before = test::thread_heap_allocations();
  loop.start(kPeriod);
  for (int k = 0; k < 400; ++k) {
    ASSERT_EQ(loop.wait(), hal::Wake::kReached);
    const std::int64_t now = clock.now_ns();
    loop.begin_stage(0);
    scan->stamp_ns = image->stamp_ns = pose.stamp_ns = now;
    // Every kind of trouble now and then, so the reasons get formatted.
    for (std::uint32_t i = 0; i < scan->count; ++i) scan->ranges_m[i] = 2.0f;
    if (k % 7 == 3) scan->ranges_m[5] = std::nanf("");
    if (k % 11 == 5) scan->ranges_m[6] = -1.0f;
    image->width = k % 13 == 4 ? 128 : 256;
    pose.yaw_rad = k % 17 == 8 ? HUGE_VAL : 0.0;
    monitor.check_link(k % 50 == 49 ? hal::LinkState::kLost : hal::LinkState::kConnected);
    monitor.check_scan(*scan, k % 40 < 30, now);  // stops for 10 ticks: stale
    monitor.check_image(*image, k % 2 == 0, now);
    monitor.check_pose(pose, true, now);
    padded->step_bytes = 400;  // 16 bytes of padding a row
    pack_rows(*padded);
    volatile bool ok = monitor.ok();
    (void)ok;
    loop.end_stage(0);
    {
      auto timer = loop.time_stage(1);
      clock.advance(k % 31 == 0 ? 3 * kPeriod : kPeriod / 4);  // some overruns
    }
    if (k % 40 == 0) {
      fill_status(loop.stats(), status);
      format_table(loop.stats(), table);
      monitor.format_counts(status.failsafe_reason);
    }
    loop.finish();
  }
  EXPECT_EQ(test::thread_heap_allocations() - before, 0u);
  // The counter itself works: an allocation here is seen.
  const std::size_t after = test::thread_heap_allocations();
  auto probe = std::make_unique<int>(1);
  EXPECT_GT(test::thread_heap_allocations(), after);
  EXPECT_GT(loop.overruns(), 0u);
  EXPECT_GT(monitor.count(Input::kScanner, Fault::kStale), 0u);
  EXPECT_GT(monitor.count(Input::kScanner, Fault::kNanRange), 0u);
}

}  // namespace
}  // namespace bcnav::fw::control
