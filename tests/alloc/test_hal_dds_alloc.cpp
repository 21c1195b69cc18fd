// The DDS board's control-thread side allocates nothing: against bcnav-sim in lockstep, after
// warm-up, 1,000 ticks of sleeping on the board's clock, reading every sensor, writing the
// drive command and the telemetry touch no heap on the calling thread. The middleware's and
// the board's own threads may allocate; they are not the control thread. Own binary, label
// alloc, no sanitizers (this binary replaces the allocator).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "hal/dds/dds_board.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/support/programs.hpp"

namespace bcnav::hal::dds {
namespace {

using namespace std::chrono_literals;

TEST(HalDdsAlloc, TheHookSeesAnAllocationOnThisThread) {
  const std::size_t before = test::thread_heap_allocations();
  auto p = std::make_unique<std::vector<int>>(100);
  EXPECT_GE(test::thread_heap_allocations(), before + 2);  // the vector object and its storage
}

// Everything the loop needs is made before it: the image alone is 192 KiB.
struct LoopBuffers {
  ScanData scan;
  PoseData pose;
  ContactData contact;
  ImageData image;
  ActivationsData activations;
  StatusData status;
};

TEST(HalDdsAlloc, LockstepControlThreadAllocatesNothing) {
  constexpr int kWarmup = 50;
  constexpr int kMeasured = 1000;
  constexpr int kTicks = kWarmup + kMeasured;
  const int domain = test::test_domain(21);
  const std::string log = test::temp_path("hal_dds_alloc_sim.log");
  DdsBoard dds({.domain = domain, .lockstep_patience = 20s});
  Board b = dds.board();
  tools::Child sim =
      test::start_program("bcnav-sim",
                          {"--domain", std::to_string(domain), "--clock", "lockstep", "--duration",
                           std::to_string(kTicks * 0.05), "--print-every", "0"},
                          log);
  auto buf = std::make_unique<LoopBuffers>();
  buf->activations.cells = 3;
  buf->activations.count = 24;
  const char mode[] = "train-cnn";
  std::copy(std::begin(mode), std::end(mode), buf->status.mode.begin());
  buf->status.stage_count = 3;
  for (std::size_t i = 0; i < 3; ++i) buf->status.stages[i].name = {'s', char('0' + i)};

  std::int64_t period = 0;
  std::size_t before = 0;
  int frames = 0;
  int missing = 0;
  int not_reached = 0;
  for (int i = 0; i < kTicks; ++i) {
    if (i == kWarmup) before = test::thread_heap_allocations();
    const std::int64_t deadline = i * period;
    if (b.clock.sleep_until(deadline) != Wake::kReached) {
      ++not_reached;
      break;
    }
    if (i == 0) period = b.clock.period_ns();
    const std::int64_t now = b.clock.now_ns();
    const std::int64_t t0 = b.clock.elapsed_ns();
    if (!b.scanner.read(buf->scan)) ++missing;
    if (!b.pose.read(buf->pose)) ++missing;
    b.contact.read(buf->contact);
    const bool frame = b.camera.read(buf->image);
    if (b.link.state() != LinkState::kConnected) ++missing;
    b.drive.write({.stamp_ns = now, .linear_mps = 0.2, .angular_rps = 0.4});
    if (frame) {
      ++frames;
      buf->activations.stamp_ns = now;
      buf->activations.predicted[0] = static_cast<float>(i);
      b.telemetry.publish(buf->activations);
    }
    if (i % 20 == 0) {
      buf->status.stamp_ns = now;
      buf->status.ticks = static_cast<std::uint64_t>(i);
      buf->status.jitter_max_us = static_cast<double>(b.clock.elapsed_ns() - t0) * 1e-3;
      b.telemetry.publish(buf->status);
    }
  }
  const std::size_t allocations = test::thread_heap_allocations() - before;
  ASSERT_EQ(not_reached, 0) << "the simulation stopped answering; log:\n" << test::read_file(log);
  EXPECT_EQ(missing, 0);
  EXPECT_EQ(frames, kTicks / 2);
  EXPECT_EQ(allocations, 0u) << "heap allocations on the control thread over " << kMeasured
                             << " ticks";
  std::printf(
      "[hal_dds_alloc] %d ticks measured: %zu allocations on the control thread, %zu in "
      "the process so far\n",
      kMeasured, allocations, test::heap_allocations());
  const auto code = sim.wait(20s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0);
  const DdsBoardStats st = dds.stats();
  EXPECT_EQ(st.ticks_reached, static_cast<std::uint64_t>(kTicks));
  EXPECT_GT(st.activations_sent, 0u);
  EXPECT_GT(st.status_sent, 0u);
  EXPECT_EQ(st.failed_writes, 0u);
}

}  // namespace
}  // namespace bcnav::hal::dds
