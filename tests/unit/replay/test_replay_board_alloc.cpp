// The control-thread side of the replay board - clock sleeps, sensor reads, drive writes -
// allocates nothing once the first tick has been handled (the controller's loop is held to
// zero allocations, and the board's calls run on that thread).
#include <gtest/gtest.h>

#include "hal/replay/replay_board.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/unit/replay/recording_builder.hpp"

namespace bcnav {
namespace {

TEST(ReplayBoardAlloc, ControlThreadAllocatesNothingAfterTheFirstTick) {
  auto source = std::make_unique<hal::replay::MemorySource>("mem.mcap");
  test::RecordingBuilder(*source).run({.ticks = 200, .contact_tick = 50});
  hal::replay::ReplayBoard board(std::move(source));
  hal::Board b = board.board();
  hal::ScanData scan;
  hal::PoseData pose;
  hal::ContactData contact;
  auto image = std::make_unique<hal::ImageData>();
  std::int64_t deadline = 0;
  std::size_t before = 0;
  int ticks = 0;
  while (b.clock.sleep_until(deadline) == hal::Wake::kReached) {
    if (ticks == 1) before = test::thread_heap_allocations();
    b.scanner.read(scan);
    b.camera.read(*image);
    b.pose.read(pose);
    b.contact.read(contact);
    hal::DriveCommand c;
    c.stamp_ns = b.clock.now_ns();
    c.linear_mps = pose.x_m;
    c.angular_rps = static_cast<double>(scan.ranges_m[0]);
    b.drive.write(c);
    b.link.state();
    b.telemetry.publish(hal::StatusData{});
    deadline = c.stamp_ns + b.clock.period_ns();
    ++ticks;
  }
  const std::size_t after = test::thread_heap_allocations();
  EXPECT_EQ(ticks, 200);
  EXPECT_EQ(after - before, 0u);
  EXPECT_EQ(board.result().report.divergences, 0u);
}

}  // namespace
}  // namespace bcnav
