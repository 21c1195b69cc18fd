// bcnav-sim as a separate process, driven over DDS by a small lockstep peer.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tests/support/programs.hpp"
#include "tools/drive_script/lockstep_peer.hpp"

namespace bcnav {
namespace {

using namespace std::chrono_literals;
using test::start_program;
using tools::Child;

using test::json_int;
using test::temp_path;

TEST(SimLockstep, ExchangesTicksInOrderWithoutSkipping) {
  const int domain = test::test_domain(1);
  const int kTicks = 300;
  const std::string stats = temp_path("lockstep_stats.json");
  const std::string log = temp_path("lockstep_sim.log");
  tools::LockstepPeer peer({.domain = domain});
  Child sim =
      start_program("bcnav-sim",
                    {"--domain", std::to_string(domain), "--clock", "lockstep", "--duration",
                     std::to_string(kTicks * 0.05), "--stats", stats, "--print-every", "5"},
                    log);

  tools::TickSamples s;
  std::int64_t period = 0;
  int frames = 0;
  for (int i = 0; i < kTicks; ++i) {
    ASSERT_TRUE(peer.next(s, 20s)) << "no tick " << i << "; sim log:\n" << test::read_file(log);
    ASSERT_EQ(s.tick.tick(), static_cast<std::uint64_t>(i)) << "ticks out of order";
    period = s.tick.period_ns();
    ASSERT_EQ(period, 50'000'000);
    const std::int64_t stamp = static_cast<std::int64_t>(i) * period;
    EXPECT_EQ(s.tick.header().stamp_ns(), stamp);
    EXPECT_EQ(s.scan.header().stamp_ns(), stamp);
    EXPECT_EQ(s.pose.header().stamp_ns(), stamp);
    EXPECT_EQ(s.scan.count(), 24u);
    for (std::uint32_t r = 0; r < s.scan.count(); ++r) {
      ASSERT_TRUE(std::isfinite(s.scan.ranges_m()[r]));
      ASSERT_GE(s.scan.ranges_m()[r], s.scan.range_min_m());
      ASSERT_LE(s.scan.ranges_m()[r], s.scan.range_max_m());
    }
    if (i % 2 == 0) {
      ASSERT_TRUE(s.has_camera) << "camera due at 10 Hz on tick " << i;
      EXPECT_EQ(s.camera.header().stamp_ns(), stamp);
      EXPECT_EQ(s.camera.width(), 256);
      ++frames;
    } else {
      EXPECT_FALSE(s.has_camera);
    }
    // Turn slowly on the spot: the pose must follow the commands we send.
    peer.answer(s.tick.tick(), 0.0, 0.5);
  }
  const auto code = sim.wait(20s);
  ASSERT_TRUE(code.has_value()) << "bcnav-sim did not stop after --duration";
  EXPECT_EQ(*code, 0) << test::read_file(log);
  EXPECT_EQ(frames, kTicks / 2);

  const auto st = peer.stats();
  EXPECT_EQ(st.ticks, static_cast<std::uint64_t>(kTicks));
  EXPECT_EQ(st.skipped_ticks, 0u);
  EXPECT_EQ(st.backwards_ticks, 0u);
  EXPECT_EQ(st.stamp_errors, 0u);
  EXPECT_EQ(st.seq_gaps, 0u);
  EXPECT_EQ(st.incomplete_ticks, 0u);
  EXPECT_GT(std::abs(s.pose.yaw_rate_rps()), 0.3) << "the robot did not follow the command";

  const std::string json = test::read_file(stats);
  EXPECT_EQ(json_int(json, "accepted"), kTicks) << json;
  // Every answer is sent once, unless the simulation republished its tick twice after it (a
  // first answer lost while the endpoints matched, or one that took longer than a resend
  // period to arrive): a command refused as a duplicate or stale can only be such a repeat.
  EXPECT_LE(json_int(json, "duplicates") + json_int(json, "stale"),
            static_cast<long long>(st.answers_repeated))
      << json;
  EXPECT_EQ(json_int(json, "lost"), 0) << json;
  EXPECT_EQ(json_int(json, "failed_writes"), 0) << json;
}

TEST(SimLockstep, CountsDuplicatesGapsAndAPeerRestart) {
  const int domain = test::test_domain(2);
  const std::string stats = temp_path("faults_stats.json");
  const std::string log = temp_path("faults_sim.log");
  tools::LockstepPeer peer({.domain = domain, .session = 1111, .want_camera = false});
  Child sim = start_program(
      "bcnav-sim",
      {"--domain", std::to_string(domain), "--duration", "3", "--stats", stats, "--quiet"}, log);
  tools::TickSamples s;
  std::uint32_t session = 1111;
  for (int i = 0; i < 60; ++i) {
    ASSERT_TRUE(peer.next(s, 20s)) << test::read_file(log);
    const std::uint64_t tick = s.tick.tick();
    if (i == 10) {
      peer.send(tick, 0.1, 0.0, session);
      peer.send(tick, 0.1, 0.0, session);  // a second answer to the same tick
    } else if (i == 20) {
      peer.send(tick, 0.1, 0.0, session, /*skip_seq=*/true);  // one sample "lost"
    } else if (i == 30) {
      session = 2222;  // the controller "restarted"
      peer.send(tick, 0.1, 0.0, session);
    } else if (i == 40) {
      peer.send(tick - 1, 0.1, 0.0, session);  // stale: answers the previous tick
      peer.send(tick, 0.1, 0.0, session);
    } else if (i == 50) {
      peer.send(tick, std::nan(""), 0.0, session);  // answers, but the robot must stop
    } else {
      peer.send(tick, 0.1, 0.0, session);
    }
  }
  ASSERT_EQ(sim.wait(20s), 0) << test::read_file(log);
  const std::string json = test::read_file(stats);
  EXPECT_EQ(json_int(json, "accepted"), 59) << json;
  EXPECT_EQ(json_int(json, "invalid"), 1) << json;
  // The second answer to tick 10 is a duplicate if it arrives before the simulation moved on,
  // stale if after (both are right; which one is a race). With the stale answer of tick 40
  // there are exactly two refused answers, plus any command the peer repeated because the
  // simulation republished its tick twice after it (none unless an answer was lost or late).
  // The unit tests pin each class exactly.
  const long long refused = json_int(json, "duplicates") + json_int(json, "stale");
  EXPECT_GE(refused, 2) << json;
  EXPECT_LE(refused, 2 + static_cast<long long>(peer.stats().answers_repeated)) << json;
  EXPECT_GE(json_int(json, "stale"), 1) << json;
  EXPECT_EQ(json_int(json, "lost"), 1) << json;
  EXPECT_EQ(json_int(json, "peer_resets"), 1) << json;
  EXPECT_NE(test::read_file(log).find("controller restarted"), std::string::npos);
}

TEST(SimLockstep, LateJoiningPeerIsServedByResend) {
  const int domain = test::test_domain(3);
  const std::string log = temp_path("late_sim.log");
  Child sim = start_program("bcnav-sim",
                            {"--domain", std::to_string(domain), "--duration", "1", "--peer-wait",
                             "0", "--resend-after", "0.3", "--quiet"},
                            log);
  std::this_thread::sleep_for(1500ms);  // the simulation published tick 0 to nobody
  tools::LockstepPeer peer({.domain = domain, .want_camera = true});
  tools::TickSamples s;
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(peer.next(s, 20s))
        << "no tick " << i << " (ticks repeated to the peer " << peer.stats().repeated_ticks
        << ", answers repeated " << peer.stats().answers_repeated << "); sim log:\n"
        << test::read_file(log);
    EXPECT_EQ(s.tick.tick(), static_cast<std::uint64_t>(i));
    peer.answer(s.tick.tick(), 0.0, 0.0);
  }
  EXPECT_EQ(sim.wait(20s), 0) << test::read_file(log);
}

// Matching is two-sided: an answer written before the simulation's drive reader and the peer's
// writer had matched each other is lost for good (volatile). The simulation republishes the
// tick, and the peer must answer it again, or both wait for ever (this flaked in the tests
// above, about once in 20 suite runs on a loaded machine). The loss is injected here, at tick
// 0 (where matching loses it) and at tick 10.
TEST(SimLockstep, PeerRepeatsAnAnswerTheSimulationNeverGot) {
  const int domain = test::test_domain(4);
  const std::string stats = temp_path("lost_answer_stats.json");
  const std::string log = temp_path("lost_answer_sim.log");
  tools::LockstepPeer peer({.domain = domain, .want_camera = false});
  Child sim = start_program("bcnav-sim",
                            {"--domain", std::to_string(domain), "--duration", "1",
                             "--resend-after", "0.2", "--stats", stats, "--quiet"},
                            log);
  tools::TickSamples s;
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(peer.next(s, 20s)) << "no tick " << i << "; sim log:\n" << test::read_file(log);
    ASSERT_EQ(s.tick.tick(), static_cast<std::uint64_t>(i));
    if (i == 0 || i == 10) peer.inject_lost_command();
    peer.answer(s.tick.tick(), 0.2, 0.0);
  }
  ASSERT_EQ(sim.wait(20s), 0) << test::read_file(log);
  const auto st = peer.stats();
  EXPECT_GE(st.answers_repeated, 2u);
  const std::string json = test::read_file(stats);
  EXPECT_EQ(json_int(json, "accepted"), 20) << json;
  // Tick 10's lost command left a gap in the seq; tick 0's was before the first one received.
  EXPECT_EQ(json_int(json, "lost"), 1) << json;
  // The peer repeats an answer once the tick came twice more: two resends per lost answer.
  EXPECT_GE(json_int(json, "resends"), 4) << json;
  // One repeat per lost answer is the one accepted; any other is refused.
  EXPECT_LE(json_int(json, "duplicates") + json_int(json, "stale"),
            static_cast<long long>(st.answers_repeated) - 2)
      << json;
}

// Drives one lockstep run and returns a digest of everything the simulation published.
// `slow`: answer a few ticks late, so the simulation republishes them (--resend-after 0.1).
std::uint64_t lockstep_run_digest(int domain, const std::string& log, int seed, bool slow = false) {
  tools::LockstepPeer peer({.domain = domain});
  Child sim = start_program(
      "bcnav-sim",
      {"--domain", std::to_string(domain), "--world", "train_pillars", "--laser-noise", "0.01",
       "--camera-noise", "2", "--seed", std::to_string(seed), "--duration", "6", "--resend-after",
       "0.1", "--stats", log + ".json", "--quiet"},
      log);
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the raw sample bytes
  auto mix = [&h](const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  };
  tools::TickSamples s;
  for (int i = 0; i < 120; ++i) {
    if (!peer.next(s, 20s)) {
      ADD_FAILURE() << "seed " << seed << (slow ? " (slow)" : "") << ": no tick " << i
                    << " (answers repeated " << peer.stats().answers_repeated << ")";
      return 0;
    }
    mix(s.scan.ranges_m().data(), s.scan.count() * sizeof(float));
    const double pose[3] = {s.pose.x_m(), s.pose.y_m(), s.pose.yaw_rad()};
    mix(pose, sizeof(pose));
    if (s.has_camera) mix(s.camera.data().data(), 256 * 256 * 3);
    if (slow && i % 40 == 5) std::this_thread::sleep_for(350ms);
    // A drive that bumps into things: contacts are part of what must repeat.
    peer.answer(s.tick.tick(), 1.0, (i / 20) % 2 == 0 ? 0.0 : 0.8);
  }
  if (const auto code = sim.wait(20s); code != 0) {
    ADD_FAILURE() << "seed " << seed << (slow ? " (slow)" : "") << ": bcnav-sim "
                  << (code ? "exited with " + std::to_string(*code) : std::string("did not stop"));
    return 0;
  }
  return h;
}

TEST(SimLockstep, IsDeterministicForASeed) {
  const std::uint64_t a = lockstep_run_digest(test::test_domain(7), temp_path("det_a.log"), 5);
  const std::uint64_t b = lockstep_run_digest(test::test_domain(8), temp_path("det_b.log"), 5);
  const std::uint64_t c = lockstep_run_digest(test::test_domain(9), temp_path("det_c.log"), 6);
  ASSERT_NE(a, 0u) << test::read_file(temp_path("det_a.log"));
  ASSERT_NE(c, 0u) << test::read_file(temp_path("det_c.log"));
  EXPECT_EQ(a, b) << "two lockstep runs with the same seed and commands differ";
  EXPECT_NE(a, c) << "the seed does not reach the sensor noise";
  // Republished ticks carry the same samples: resends must not change the run.
  const std::uint64_t d =
      lockstep_run_digest(test::test_domain(10), temp_path("det_d.log"), 5, /*slow=*/true);
  EXPECT_GE(json_int(test::read_file(temp_path("det_d.log") + ".json"), "resends"), 3);
  EXPECT_EQ(a, d) << "a run with resends differs from one without";
}

TEST(SimNode, StopsCleanlyOnSigterm) {
  const int domain = test::test_domain(5);
  const std::string log = temp_path("sigterm_sim.log");
  Child sim = start_program(
      "bcnav-sim", {"--domain", std::to_string(domain), "--clock", "realtime", "--quiet"}, log);
  std::this_thread::sleep_for(1500ms);
  sim.signal(SIGTERM);
  const auto code = sim.wait(5s);
  ASSERT_TRUE(code.has_value()) << "bcnav-sim ignored SIGTERM";
  EXPECT_EQ(*code, 0) << test::read_file(log);
  EXPECT_NE(test::read_file(log).find("stopped after"), std::string::npos);
}

TEST(SimNode, RefusesABadWorldNamingTheFile) {
  const std::string bad = temp_path("bad_world.yaml");
  {
    std::ofstream f(bad);
    f << "bcnav_world: 99\nname: x\n";
  }
  const std::string log = temp_path("bad_world.log");
  Child sim = start_program(
      "bcnav-sim", {"--world", bad, "--domain", std::to_string(test::test_domain(6))}, log);
  const auto code = sim.wait(20s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 2);
  const std::string out = test::read_file(log);
  EXPECT_NE(out.find("bad_world.yaml:1"), std::string::npos) << out;
}

}  // namespace
}  // namespace bcnav
