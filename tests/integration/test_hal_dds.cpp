// The DDS board (hal/dds): against a fake simulation in this process (wire writers on a private
// domain, samples in scrambled order) and against the real bcnav-sim in lockstep.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "hal/common/monotonic.hpp"
#include "hal/dds/dds_board.hpp"
#include "hal/dds/tick_gate.hpp"
#include "idl/wire/endpoints.hpp"
#include "tests/support/programs.hpp"

namespace bcnav::hal::dds {
namespace {

using namespace std::chrono_literals;

constexpr std::int64_t kPeriod = 50'000'000;

template <class Pred>
bool eventually(Pred pred, std::chrono::milliseconds timeout = 10s) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

// The simulation's side of the wire, driven step by step by the test.
class FakeSim {
 public:
  explicit FakeSim(int domain)
      : wire({.domain = domain, .name = "fake-sim"}, [this](const msg::DriveCommand& c) {
          std::lock_guard lock(mutex);
          commands.push_back(c);
          cv.notify_all();
        }) {}

  bool all_matched() const {
    return wire.scan.current() > 0 && wire.camera.current() > 0 && wire.pose.current() > 0 &&
           wire.contact.current() > 0 && wire.clock.current() > 0 && wire.drive.current() > 0;
  }

  void send_scan(std::int64_t stamp) {
    ASSERT_TRUE(wire.scan.publish([&](msg::LaserScan& s) {
      s.header().stamp_ns(stamp);
      s.angle_min_rad(0.0f);
      s.angle_increment_rad(0.25f);
      s.range_min_m(0.05f);
      s.range_max_m(4.0f);
      s.count(24);
      for (std::uint32_t i = 0; i < 24; ++i) s.ranges_m()[i] = 0.5f + 0.1f * static_cast<float>(i);
    }));
  }
  void send_pose(std::int64_t stamp, double x) {
    ASSERT_TRUE(wire.pose.publish([&](msg::Pose2D& p) {
      p.header().stamp_ns(stamp);
      p.x_m(x);
      p.y_m(-1.5);
      p.yaw_rad(0.25);
      p.forward_mps(0.2);
      p.yaw_rate_rps(-0.1);
    }));
  }
  void send_camera(std::int64_t stamp) {
    ASSERT_TRUE(wire.camera.publish([&](msg::CameraFrame& f) {
      f.header().stamp_ns(stamp);
      f.hfov_rad(1.0f);
      f.width(4);
      f.height(2);
      f.step_bytes(12);
      f.encoding(msg::ENCODING_RGB8);
      for (std::size_t i = 0; i < 24; ++i) f.data()[i] = static_cast<std::uint8_t>(i + 7);
    }));
  }
  void send_contact(std::int64_t stamp, std::uint8_t phase, std::uint32_t total) {
    ASSERT_TRUE(wire.contact.publish([&](msg::Contact& c) {
      c.header().stamp_ns(stamp);
      c.normal_x(0.6);
      c.normal_y(0.8);
      c.surface_id(3);
      c.contacts_total(total);
      c.phase(phase);
    }));
  }
  void send_tick(std::uint64_t tick, std::uint8_t published,
                 std::uint8_t mode = msg::CLOCK_MODE_LOCKSTEP) {
    ASSERT_TRUE(wire.clock.publish([&](msg::SimTick& t) {
      t.header().stamp_ns(static_cast<std::int64_t>(tick) * kPeriod);
      t.tick(tick);
      t.period_ns(kPeriod);
      t.session(77);
      t.clock_mode(mode);
      t.published(published);
    }));
  }
  std::optional<msg::DriveCommand> next_command(std::chrono::milliseconds timeout = 5s) {
    std::unique_lock lock(mutex);
    if (!cv.wait_for(lock, timeout, [&] { return !commands.empty(); })) return std::nullopt;
    msg::DriveCommand c = commands.front();
    commands.erase(commands.begin());
    return c;
  }

  std::mutex mutex;
  std::condition_variable cv;
  std::vector<msg::DriveCommand> commands;
  wire::SimEndpoints wire;  // last: its drive listener uses the above
};

constexpr std::uint8_t kAll =
    msg::PUBLISHED_SCAN | msg::PUBLISHED_POSE | msg::PUBLISHED_CAMERA | msg::PUBLISHED_CONTACT;

TEST(DdsBoardFake, LockstepReleasesATickOnlyWithAllItsSamples) {
  const int domain = test::test_domain(11);
  DdsBoard dds({.domain = domain, .lockstep_patience = 150ms, .session = 4242});
  Board b = dds.board();
  EXPECT_TRUE(b.clock.lockstep());
  EXPECT_EQ(dds.session(), 4242u);
  EXPECT_EQ(b.link.state(), LinkState::kWaiting);

  auto sim = std::make_unique<FakeSim>(domain);
  ASSERT_TRUE(eventually([&] { return sim->all_matched(); })) << "no discovery";
  ASSERT_TRUE(eventually([&] { return b.link.state() == LinkState::kConnected; }));

  // Tick 0 lists all four topics; they come after the tick and in a scrambled order.
  sim->send_tick(0, kAll);
  EXPECT_EQ(b.clock.sleep_until(0), Wake::kTimedOut) << "released before any sample";
  sim->send_camera(0);
  EXPECT_EQ(b.clock.sleep_until(0), Wake::kTimedOut);
  sim->send_contact(0, msg::CONTACT_BEGIN, 1);
  EXPECT_EQ(b.clock.sleep_until(0), Wake::kTimedOut);
  sim->send_pose(0, 1.25);
  EXPECT_EQ(b.clock.sleep_until(0), Wake::kTimedOut) << "released without the scan";
  sim->send_scan(0);
  ASSERT_EQ(b.clock.sleep_until(0), Wake::kReached);
  EXPECT_EQ(b.clock.now_ns(), 0);
  EXPECT_EQ(b.clock.period_ns(), kPeriod);

  ScanData scan;
  ASSERT_TRUE(b.scanner.read(scan));
  EXPECT_EQ(scan.stamp_ns, 0);
  EXPECT_EQ(scan.count, 24u);
  EXPECT_FLOAT_EQ(scan.angle_increment_rad, 0.25f);
  EXPECT_FLOAT_EQ(scan.range_max_m, 4.0f);
  EXPECT_FLOAT_EQ(scan.ranges_m[0], 0.5f);
  EXPECT_FLOAT_EQ(scan.ranges_m[23], 2.8f);
  EXPECT_FALSE(b.scanner.read(scan)) << "nothing newer than the last read";
  PoseData pose;
  ASSERT_TRUE(b.pose.read(pose));
  EXPECT_DOUBLE_EQ(pose.x_m, 1.25);
  EXPECT_DOUBLE_EQ(pose.y_m, -1.5);
  EXPECT_DOUBLE_EQ(pose.yaw_rate_rps, -0.1);
  auto image = std::make_unique<ImageData>();
  ASSERT_TRUE(b.camera.read(*image));
  EXPECT_EQ(image->width, 4);
  EXPECT_EQ(image->height, 2);
  EXPECT_EQ(image->step_bytes, 12);
  EXPECT_EQ(image->encoding, PixelEncoding::kRgb8);
  EXPECT_FLOAT_EQ(image->hfov_rad, 1.0f);
  EXPECT_EQ(image->data[0], 7);
  EXPECT_EQ(image->data[23], 30);
  ContactData contact;
  ASSERT_TRUE(b.contact.read(contact));
  EXPECT_EQ(contact.contacts_total, 1u);
  EXPECT_TRUE(contact.touching);
  EXPECT_DOUBLE_EQ(contact.normal_y, 0.8);
  EXPECT_EQ(contact.seq, 1u);

  b.drive.write({.stamp_ns = b.clock.now_ns(), .linear_mps = 0.3, .angular_rps = -0.2});
  auto cmd = sim->next_command();
  ASSERT_TRUE(cmd.has_value()) << "no drive command arrived";
  EXPECT_EQ(cmd->answers_tick(), 0u);
  EXPECT_EQ(cmd->session(), 4242u);
  EXPECT_EQ(cmd->flags(), 0);
  EXPECT_DOUBLE_EQ(cmd->linear_mps(), 0.3);
  EXPECT_DOUBLE_EQ(cmd->angular_rps(), -0.2);
  EXPECT_EQ(cmd->header().stamp_ns(), 0);

  // Tick 1: the contact ended, no camera; samples before the tick this time.
  sim->send_contact(kPeriod, msg::CONTACT_END, 1);
  sim->send_pose(kPeriod, 1.5);
  sim->send_scan(kPeriod);
  sim->send_tick(1, msg::PUBLISHED_SCAN | msg::PUBLISHED_POSE | msg::PUBLISHED_CONTACT);
  ASSERT_EQ(b.clock.sleep_until(kPeriod), Wake::kReached);
  EXPECT_FALSE(b.camera.read(*image)) << "no frame on an odd tick";
  ASSERT_TRUE(b.contact.read(contact));
  EXPECT_FALSE(contact.touching);
  b.drive.write({.stamp_ns = b.clock.now_ns(), .stop = true});
  cmd = sim->next_command();
  ASSERT_TRUE(cmd.has_value());
  EXPECT_EQ(cmd->answers_tick(), 1u);
  EXPECT_EQ(cmd->flags(), msg::DRIVE_FLAG_STOP);

  // The simulation's resends of tick 1 (as if our answer never reached it): counted, the clock
  // stays. The first could be the SimTick of a resend that crossed our answer; on the second
  // the answer is sent again, unchanged (hal/dds/answer_repeat.hpp).
  sim->send_tick(1, msg::PUBLISHED_SCAN | msg::PUBLISHED_POSE | msg::PUBLISHED_CONTACT);
  ASSERT_TRUE(eventually([&] { return dds.stats().ticks_repeated == 1; }));
  EXPECT_EQ(b.clock.now_ns(), kPeriod);
  EXPECT_FALSE(sim->next_command(300ms).has_value()) << "answered again on the first repeat";
  sim->send_tick(1, msg::PUBLISHED_SCAN | msg::PUBLISHED_POSE | msg::PUBLISHED_CONTACT);
  ASSERT_TRUE(eventually([&] { return dds.stats().ticks_repeated == 2; }));
  EXPECT_EQ(b.clock.now_ns(), kPeriod);
  cmd = sim->next_command();
  ASSERT_TRUE(cmd.has_value()) << "the answer to the repeated tick was not sent again";
  EXPECT_EQ(cmd->answers_tick(), 1u);
  EXPECT_EQ(cmd->flags(), msg::DRIVE_FLAG_STOP);
  EXPECT_TRUE(eventually([&] { return dds.stats().drive_resent == 1; }));

  // Tick 2 lists a camera frame that was lost: a newer frame is already in. Released, counted.
  sim->send_camera(3 * kPeriod);
  sim->send_scan(2 * kPeriod);
  sim->send_pose(2 * kPeriod, 1.75);
  sim->send_tick(2, msg::PUBLISHED_SCAN | msg::PUBLISHED_POSE | msg::PUBLISHED_CAMERA);
  ASSERT_EQ(b.clock.sleep_until(2 * kPeriod), Wake::kReached);

  // A real-time tick does not move a lockstep clock.
  sim->send_tick(5, msg::PUBLISHED_SCAN, msg::CLOCK_MODE_REALTIME);
  ASSERT_TRUE(eventually([&] { return dds.stats().ticks_ignored == 1; }));
  EXPECT_EQ(b.clock.now_ns(), 2 * kPeriod);

  // Intra-process delivery runs the fake's reader inside the sender's write: count after it.
  ASSERT_TRUE(eventually([&] { return dds.stats().drive_sent == 2; }));
  const DdsBoardStats st = dds.stats();
  EXPECT_EQ(st.ticks_reached, 3u);
  EXPECT_EQ(st.ticks_incomplete, 1u);
  EXPECT_EQ(st.ticks_backwards, 0u);
  EXPECT_EQ(st.received[index(SensorTopic::kScan)], 3u);
  EXPECT_EQ(st.received[index(SensorTopic::kClock)], 6u);
  EXPECT_EQ(st.seq_gaps[index(SensorTopic::kScan)], 0u);
  EXPECT_EQ(st.failed_writes, 0u);
  EXPECT_EQ(st.sim_session, 77u);

  sim.reset();  // the simulation shuts down: its endpoints unmatch at once
  EXPECT_TRUE(eventually([&] { return b.link.state() == LinkState::kLost; }));
}

TEST(DdsBoardFake, StopWakesALockstepSleep) {
  DdsBoard dds({.domain = test::test_domain(12), .lockstep_patience = 10s});
  Board b = dds.board();
  std::thread stopper([&] {
    std::this_thread::sleep_for(100ms);
    dds.stop();
  });
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(b.clock.sleep_until(0), Wake::kStopped);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 5s);
  stopper.join();
  dds.stop();  // idempotent
}

TEST(DdsBoardFake, RealTimeIgnoresSimTicksAndAnswersNoTick) {
  const int domain = test::test_domain(13);
  DdsBoard dds({.domain = domain, .lockstep = false});
  Board b = dds.board();
  EXPECT_FALSE(b.clock.lockstep());
  EXPECT_EQ(b.clock.period_ns(), 0);
  FakeSim sim(domain);
  ASSERT_TRUE(eventually([&] { return sim.all_matched(); }));
  sim.send_scan(123);
  sim.send_tick(7, msg::PUBLISHED_SCAN);
  ASSERT_TRUE(eventually([&] { return dds.stats().ticks_ignored == 1; }));
  ScanData scan;
  ASSERT_TRUE(eventually([&] { return b.scanner.read(scan); }));
  EXPECT_EQ(scan.stamp_ns, 123);
  const std::int64_t now = b.clock.now_ns();
  EXPECT_GT(now, 0);
  b.drive.write({.stamp_ns = now, .linear_mps = 0.1});
  auto cmd = sim.next_command();
  ASSERT_TRUE(cmd.has_value());
  EXPECT_EQ(cmd->answers_tick(), 0u);
  EXPECT_EQ(cmd->header().stamp_ns(), now);
  EXPECT_EQ(dds.stats().ticks_reached, 0u);
}

// The gate's less common paths, without the middleware.
TEST(TickGate, RestartRepeatSupersedeAndBackwards) {
  TickGate g;
  constexpr std::uint8_t kScanPose = 1 | 2;
  EXPECT_FALSE(g.on_tick(
      {.stamp_ns = 0, .tick = 0, .period_ns = kPeriod, .session = 1, .published = kScanPose}));
  EXPECT_FALSE(g.on_sample(kGatePose, 0));
  auto r = g.on_sample(kGateScan, 0);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->tick, 0u);
  // A newer tick supersedes a pending one; an older one than the pending is ignored.
  EXPECT_FALSE(g.on_tick({kPeriod, 1, kPeriod, 1, kScanPose}));
  EXPECT_FALSE(g.on_tick({2 * kPeriod, 2, kPeriod, 1, kScanPose}));
  EXPECT_FALSE(g.on_tick({kPeriod, 1, kPeriod, 1, kScanPose}));
  EXPECT_EQ(g.counters().superseded, 1u);
  EXPECT_EQ(g.counters().backwards, 1u);
  EXPECT_FALSE(g.on_sample(kGateScan, 2 * kPeriod));
  ASSERT_TRUE(g.on_sample(kGatePose, 2 * kPeriod));
  EXPECT_FALSE(g.on_tick({0, 0, kPeriod, 1, kScanPose}));  // older than reached
  EXPECT_EQ(g.counters().backwards, 2u);
  // A resend whose contacts never came: the resend releases it (scan and pose come again).
  EXPECT_FALSE(g.on_tick({3 * kPeriod, 3, kPeriod, 1, kScanPose | 8}));
  EXPECT_FALSE(g.on_sample(kGateScan, 3 * kPeriod));
  EXPECT_FALSE(g.on_sample(kGatePose, 3 * kPeriod));
  ASSERT_TRUE(g.on_tick({3 * kPeriod, 3, kPeriod, 1, kScanPose | 8}));
  EXPECT_EQ(g.counters().incomplete, 1u);
  EXPECT_EQ(g.counters().repeated, 1u);
  // The simulation restarts (new session): tick 0 again, and the old session's samples (newer
  // stamps) do not count as "already past" for it.
  EXPECT_FALSE(g.on_tick({0, 0, kPeriod, 2, kScanPose}));
  EXPECT_EQ(g.counters().restarts, 1u);
  EXPECT_FALSE(g.on_sample(kGateScan, 0));
  r = g.on_sample(kGatePose, 0);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->stamp_ns, 0);
  EXPECT_EQ(g.counters().incomplete, 1u);
  EXPECT_EQ(g.counters().reached, 4u);
}

TEST(DdsBoardSim, LockstepAgainstBcnavSim) {
  const int domain = test::test_domain(14);
  constexpr int kTicks = 200;
  const std::string stats = test::temp_path("hal_dds_sim_stats.json");
  const std::string log = test::temp_path("hal_dds_sim.log");
  DdsBoard dds({.domain = domain, .lockstep_patience = 20s});
  Board b = dds.board();
  tools::Child sim =
      test::start_program("bcnav-sim",
                          {"--domain", std::to_string(domain), "--clock", "lockstep", "--duration",
                           std::to_string(kTicks * 0.05), "--stats", stats, "--print-every", "5"},
                          log);

  ScanData scan;
  PoseData pose;
  ContactData contact;
  auto image = std::make_unique<ImageData>();
  std::int64_t period = 0;
  std::int64_t first_ns = 0;
  std::int64_t last_ns = 0;
  std::int64_t written_ns = 0;
  std::int64_t round_trip_sum = 0;
  std::int64_t round_trip_max = 0;
  int frames = 0;
  for (int i = 0; i < kTicks; ++i) {
    const std::int64_t deadline = i * period;
    ASSERT_EQ(b.clock.sleep_until(deadline), Wake::kReached) << "tick " << i << "; sim log:\n"
                                                             << test::read_file(log);
    const std::int64_t woke = monotonic_ns();
    if (i == 0) {
      period = b.clock.period_ns();
      ASSERT_EQ(period, kPeriod);
      first_ns = woke;
    } else {
      round_trip_sum += woke - written_ns;
      round_trip_max = std::max(round_trip_max, woke - written_ns);
    }
    last_ns = woke;
    ASSERT_EQ(b.clock.now_ns(), deadline) << "tick skipped or repeated at " << i;
    ASSERT_TRUE(b.scanner.read(scan)) << i;
    EXPECT_EQ(scan.stamp_ns, deadline);
    EXPECT_EQ(scan.count, 24u);
    ASSERT_TRUE(b.pose.read(pose)) << i;
    EXPECT_EQ(pose.stamp_ns, deadline);
    b.contact.read(contact);
    const bool frame = b.camera.read(*image);
    if (i % 2 == 0) {
      ASSERT_TRUE(frame) << "camera due at 10 Hz on tick " << i;
      EXPECT_EQ(image->stamp_ns, deadline);
      EXPECT_EQ(image->width, 256);
      EXPECT_EQ(image->encoding, PixelEncoding::kRgb8);
      ++frames;
    } else {
      EXPECT_FALSE(frame) << "no camera on odd tick " << i;
    }
    EXPECT_EQ(b.link.state(), LinkState::kConnected);
    written_ns = monotonic_ns();
    b.drive.write({.stamp_ns = b.clock.now_ns(), .linear_mps = 0.0, .angular_rps = 0.5});
  }
  const auto code = sim.wait(20s);
  ASSERT_TRUE(code.has_value()) << "bcnav-sim did not stop after --duration";
  EXPECT_EQ(*code, 0) << test::read_file(log);
  EXPECT_EQ(frames, kTicks / 2);
  EXPECT_GT(std::abs(pose.yaw_rate_rps), 0.3) << "the robot did not follow the commands";

  const double seconds = static_cast<double>(last_ns - first_ns) * 1e-9;
  const DdsBoardStats st = dds.stats();
  std::printf(
      "[hal_dds] lockstep vs bcnav-sim (camera 256x256 every 2nd tick): %d ticks in %.3f s = "
      "%.1f ticks/s; drive->next tick round trip mean %.0f us max %.0f us\n",
      kTicks - 1, seconds, (kTicks - 1) / seconds,
      static_cast<double>(round_trip_sum) / (kTicks - 1) * 1e-3,
      static_cast<double>(round_trip_max) * 1e-3);
  const char* names[] = {"scan", "pose", "camera", "contact", "clock"};
  for (std::size_t t = 0; t < kSensorTopics; ++t) {
    std::printf("[hal_dds] %-7s received %llu, listener threads %u, overlapping calls %llu\n",
                names[t], static_cast<unsigned long long>(st.received[t]), st.listener_threads[t],
                static_cast<unsigned long long>(st.listener_overlaps[t]));
  }
  EXPECT_EQ(st.ticks_reached, static_cast<std::uint64_t>(kTicks));
  EXPECT_EQ(st.ticks_incomplete, 0u);
  EXPECT_EQ(st.ticks_backwards, 0u);
  EXPECT_EQ(st.failed_writes, 0u);
  for (std::size_t t = 0; t < kSensorTopics; ++t) EXPECT_EQ(st.seq_gaps[t], 0u) << names[t];

  const std::string json = test::read_file(stats);
  EXPECT_EQ(test::json_int(json, "accepted"), kTicks) << json;
  EXPECT_EQ(test::json_int(json, "duplicates"), 0) << json;
  EXPECT_EQ(test::json_int(json, "stale"), 0) << json;
  EXPECT_EQ(test::json_int(json, "future"), 0) << json;
  EXPECT_EQ(test::json_int(json, "lost"), 0) << json;
}

}  // namespace
}  // namespace bcnav::hal::dds
