// The DDS board's hand-overs under load (hal/dds/dds_board): a fake simulation in this process
// publishes scans, frames and poses as fast as it can from a thread of its own, the board's
// listeners fill the Latest<> slots on the middleware's threads, the test's control thread reads
// them and writes drive commands, and the board's sender thread sends them. Every sample read is
// whole and newer than the one before; the last command reaches the simulation. Label tsan:
// ThreadSanitizer checks the listener-to-loop and loop-to-sender hand-overs (Fast DDS itself is
// not instrumented; tools/tsan.supp).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <thread>

#include "hal/dds/dds_board.hpp"
#include "idl/wire/endpoints.hpp"
#include "tests/support/programs.hpp"

namespace bcnav::hal::dds {
namespace {

using namespace std::chrono_literals;

constexpr std::uint64_t kSamples = 2000;
constexpr std::uint32_t kRays = 24;
constexpr std::uint16_t kWidth = 16;
constexpr std::uint16_t kHeight = 8;

float ray(std::uint64_t seq, std::uint32_t i) {
  return static_cast<float>(seq % 1000) * 0.001f + static_cast<float>(i);
}
std::uint8_t pixel(std::uint64_t seq, std::size_t i) {
  return static_cast<std::uint8_t>(seq * 13u + i);
}

template <class Pred>
bool eventually(Pred pred, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

struct Seen {
  std::uint64_t read = 0;
  std::uint64_t torn = 0;
  std::uint64_t backwards = 0;
  std::uint64_t last = 0;
  void add(std::uint64_t seq, bool whole) {
    ++read;
    torn += !whole;
    backwards += seq <= last;
    last = seq;
  }
};

TEST(DdsBoardStress, SamplesReachTheLoopWholeAndCommandsReachTheSimulation) {
  const int domain = test::test_domain(71);
  DdsBoardOptions options;
  options.domain = domain;
  options.lockstep = false;
  options.participant_name = "stress-controller";
  DdsBoard dds(options);
  Board b = dds.board();

  std::mutex mutex;
  std::int64_t last_command = 0;
  std::uint64_t commands = 0;
  std::uint64_t commands_backwards = 0;
  std::uint64_t commands_torn = 0;
  wire::ParticipantOptions sim_options;
  sim_options.domain = domain;
  sim_options.name = "stress-sim";
  wire::SimEndpoints sim(sim_options, [&](const msg::DriveCommand& c) {
    std::lock_guard lock(mutex);
    ++commands;
    commands_backwards += c.header().stamp_ns() <= last_command;
    commands_torn += c.linear_mps() != static_cast<double>(c.header().stamp_ns()) * 1e-3;
    last_command = c.header().stamp_ns();
  });
  ASSERT_TRUE(eventually(
      [&] {
        return sim.scan.current() > 0 && sim.camera.current() > 0 && sim.pose.current() > 0 &&
               sim.drive.current() > 0;
      },
      20s))
      << "the board and the fake simulation did not match";

  std::atomic<bool> published_all{false};
  std::uint64_t ok = 0;  // the simulation thread's, read after join()
  std::thread simulation([&] {
    for (std::uint64_t seq = 1; seq <= kSamples; ++seq) {
      const auto stamp = static_cast<std::int64_t>(seq);
      // The stamp names the sample (the wire's writers number header.seq themselves).
      ok += sim.scan.publish([&](msg::LaserScan& s) {
        s.header().stamp_ns(stamp);
        s.range_max_m(4.0f);
        s.count(kRays);
        for (std::uint32_t i = 0; i < kRays; ++i) s.ranges_m()[i] = ray(seq, i);
      });
      ok += sim.camera.publish([&](msg::CameraFrame& f) {
        f.header().stamp_ns(stamp);
        f.width(kWidth);
        f.height(kHeight);
        f.step_bytes(kWidth * 3);
        f.encoding(msg::ENCODING_RGB8);
        for (std::size_t i = 0; i < std::size_t{kWidth} * kHeight * 3; ++i) {
          f.data()[i] = pixel(seq, i);
        }
      });
      ok += sim.pose.publish([&](msg::Pose2D& p) {
        p.header().stamp_ns(stamp);
        p.x_m(static_cast<double>(seq));
        p.y_m(-static_cast<double>(seq));
      });
      if (seq % 16 == 0) std::this_thread::yield();
    }
    published_all.store(true, std::memory_order_release);
  });

  // The control thread: read whatever is newest, check it, answer with a drive command.
  Seen scans, frames, poses;
  ScanData scan;
  ImageData frame;
  PoseData pose;
  std::int64_t command = 0;
  const auto deadline = std::chrono::steady_clock::now() + 120s;
  for (;;) {
    const bool done = published_all.load(std::memory_order_acquire);
    if (b.scanner.read(scan)) {
      const auto seq = static_cast<std::uint64_t>(scan.stamp_ns);
      bool whole = scan.count == kRays;
      for (std::uint32_t i = 0; i < kRays; ++i) whole = whole && scan.ranges_m[i] == ray(seq, i);
      scans.add(seq, whole);
    }
    if (b.camera.read(frame)) {
      const auto seq = static_cast<std::uint64_t>(frame.stamp_ns);
      bool whole = frame.width == kWidth && frame.height == kHeight;
      for (std::size_t i = 0; i < std::size_t{kWidth} * kHeight * 3; ++i) {
        whole = whole && frame.data[i] == pixel(seq, i);
      }
      frames.add(seq, whole);
    }
    if (b.pose.read(pose)) {
      const auto seq = static_cast<std::uint64_t>(pose.stamp_ns);
      poses.add(seq, pose.x_m == static_cast<double>(seq) && pose.y_m == -static_cast<double>(seq));
    }
    ++command;
    b.drive.write({.stamp_ns = command, .linear_mps = static_cast<double>(command) * 1e-3});
    if (done && scans.last == kSamples && frames.last == kSamples && poses.last == kSamples) break;
    if (done && std::chrono::steady_clock::now() > deadline) break;
    std::this_thread::sleep_for(100us);
  }
  simulation.join();
  EXPECT_EQ(ok, 3 * kSamples) << "the middleware refused samples";

  EXPECT_EQ(scans.torn, 0u);
  EXPECT_EQ(frames.torn, 0u);
  EXPECT_EQ(poses.torn, 0u);
  EXPECT_EQ(scans.backwards + frames.backwards + poses.backwards, 0u);
  // Intra-process delivery of the newest sample: the last one published is the last one read.
  EXPECT_EQ(scans.last, kSamples);
  EXPECT_EQ(frames.last, kSamples);
  EXPECT_EQ(poses.last, kSamples);
  EXPECT_GT(scans.read, 1u);

  // The drive topic is reliable: the last command written reaches the simulation.
  EXPECT_TRUE(eventually(
      [&] {
        std::lock_guard lock(mutex);
        return last_command == command;
      },
      20s))
      << "the last drive command was not delivered";
  dds.stop();
  std::lock_guard lock(mutex);
  EXPECT_EQ(commands_backwards, 0u);
  EXPECT_EQ(commands_torn, 0u);
  EXPECT_GE(commands, 1u);
  EXPECT_EQ(dds.stats().failed_writes, 0u);
}

}  // namespace
}  // namespace bcnav::hal::dds
