// bcnav-sim in real time keeps its rates without waiting for a controller. Wide bands: the
// machine is shared; this runs alone (not in parallel with other tests).
#include <gtest/gtest.h>

#include "tests/support/programs.hpp"
#include "tools/drive_script/lockstep_peer.hpp"

namespace bcnav {
namespace {

using namespace std::chrono_literals;
using test::json_int;
using test::start_program;
using test::temp_path;
using tools::Child;

TEST(SimRealtime, KeepsItsRateWithoutWaitingForAnybody) {
  const int domain = test::test_domain(4);
  const std::string stats = temp_path("rt_stats.json");
  const std::string log = temp_path("rt_sim.log");
  tools::LockstepPeer peer({.domain = domain, .want_camera = true});
  Child sim = start_program("bcnav-sim",
                            {"--domain", std::to_string(domain), "--clock", "realtime",
                             "--duration", "4", "--stats", stats, "--quiet"},
                            log);
  // Never answer: real time must not wait. Watch a 2 s window.
  tools::TickSamples s;
  ASSERT_TRUE(peer.next(s, 20s)) << test::read_file(log);
  const auto t0 = std::chrono::steady_clock::now();
  const auto before = peer.stats();
  const std::uint64_t first_tick = s.tick.tick();
  const std::int64_t first_stamp = s.tick.header().stamp_ns();
  std::int64_t last_stamp = first_stamp;
  std::uint64_t last_tick = first_tick;
  while (std::chrono::steady_clock::now() - t0 < 2s) {
    if (peer.next(s, 1s)) {
      EXPECT_GT(s.tick.header().stamp_ns(), last_stamp) << "stamps must increase";
      last_stamp = s.tick.header().stamp_ns();
      last_tick = s.tick.tick();
    }
  }
  const double window =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto after = peer.stats();
  ASSERT_GT(last_tick, first_tick + 10) << "the simulation stalled";

  // The rate the simulation keeps, from its own CLOCK_MONOTONIC stamps: absolute deadlines
  // keep the mean period exact even when single periods start late.
  const double period_s = static_cast<double>(last_stamp - first_stamp) * 1e-9 /
                          static_cast<double>(last_tick - first_tick);
  EXPECT_NEAR(period_s, 0.050, 0.001);
  // Its clock runs with the wall clock: the ticks seen in the window span the window.
  const double spanned_s = static_cast<double>(last_tick - first_tick) * 0.050;
  EXPECT_NEAR(spanned_s, window, 0.25 * window);
  // What arrives (wide bands: delivery shares two cores with everything else; lost samples
  // show as tick numbers the simulation skipped, which real time may do but never backwards).
  const double scan_hz = static_cast<double>(after.scans - before.scans) / window;
  const double frame_hz = static_cast<double>(after.frames - before.frames) / window;
  EXPECT_GT(scan_hz, 10.0);
  EXPECT_LT(scan_hz, 22.0);
  EXPECT_GT(frame_hz, 5.0);
  EXPECT_LT(frame_hz, 11.0);
  EXPECT_EQ(after.backwards_ticks, 0u);
  std::printf("realtime: period %.4f s from stamps, scans %.1f Hz, frames %.1f Hz received\n",
              period_s, scan_hz, frame_hz);
  ASSERT_EQ(sim.wait(20s), 0) << test::read_file(log);
  const std::string json = test::read_file(stats);
  EXPECT_EQ(json_int(json, "accepted"), 0) << json;
  EXPECT_GE(json_int(json, "ticks"), 76) << json;  // 4 s at 20 Hz, minus start-up slack
}

}  // namespace
}  // namespace bcnav
