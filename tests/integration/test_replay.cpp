// Replay of a recorded lockstep run, end to end:
//  - record: bcnav-sim + bcnav-controller in lockstep for 10 s, recorded by bcnav-record;
//  - bcnav-controller --hal replay with the same options: bit for bit the recorded commands;
//  - the same with another --seed: the divergence is found, tick and field named, exit code 3;
//  - bcnav-replay dds --lockstep against an unchanged bcnav-controller --clock lockstep: no
//    divergence either;
//  - bcnav-replay info lists the topics and their counts.
#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <mutex>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "bcnav_msgs/DriveCommandPubSubTypes.h"
#include "bcnav_msgs/LaserScanPubSubTypes.h"
#include "hal/replay/cdr_decode.hpp"
#include "hal/replay/mcap_source.hpp"
#include "hal/replay/tick_assembler.hpp"
#include "idl/wire/participant.hpp"
#include "tests/support/programs.hpp"

namespace bcnav {
namespace {

using namespace std::chrono_literals;
using test::json_int;
using test::log_shows;
using test::read_file;
using test::start_program;
using test::temp_path;
using tools::Child;

const std::vector<std::string> kControllerOptions{"--mode", "train-laser",   "--cells",
                                                  "b8",     "--print-every", "0"};

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// What a recording holds, as the replay sees it: ticks rebuilt, how many of them incomplete,
// and the controller's commands.
struct RecordingCheck : hal::replay::TickSink {
  bool on_tick(const hal::replay::AssembledTick& t) override {
    if (t.missing != 0) ++incomplete;
    if (first_tick < 0) first_tick = static_cast<long long>(t.tick->tick());
    ++ticks;
    return true;
  }
  void on_recorded_drive(const msg::DriveCommand&) override { ++drives; }
  long long first_tick = -1;
  int ticks = 0, incomplete = 0, drives = 0;
};

RecordingCheck check_recording(const std::string& path) {
  RecordingCheck c;
  hal::replay::McapSource source(path);
  hal::replay::TickAssembler assembler(path, c);
  source.read([&](const hal::replay::RecordedMessage& m) { return assembler.add(m); });
  assembler.finish();
  return c;
}

// Records one 10 s lockstep run for the tests of this file with bcnav-record, in the order
// docs/tools.md gives for a complete recording: the recorder, then the controller (it waits for
// the simulation), and once the recorder has subscribed to the controller's topics, the
// simulation, which holds tick 0 until every sensor topic has both readers (--min-readers 2).
class ReplayTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    path_ = temp_path("run.mcap");
    try {
      record();
      check_ = check_recording(path_);
    } catch (const std::exception& e) {
      setup_error_ = e.what();
    }
  }
  static void record() {
    const int domain = test::test_domain(53);
    const std::string d = std::to_string(domain);
    Child recorder =
        start_program("bcnav-record", {"-o", path_, "--domain", d}, temp_path("record.log"));
    Child controller =
        start_program("bcnav-controller",
                      with({"--domain", d, "--clock", "lockstep", "--duration", "10", "--seed", "1",
                            "--stats", temp_path("record_controller.json")},
                           kControllerOptions),
                      temp_path("record_controller.log"));
    if (!log_shows(
            temp_path("record.log"),
            {"recording bcnav/drive", "recording bcnav/activations", "recording bcnav/status"},
            30s)) {
      throw std::runtime_error("the recorder never subscribed to the controller's topics: " +
                               read_file(temp_path("record.log")));
    }
    std::this_thread::sleep_for(
        500ms);  // matching is two-sided: let the controller's side catch up
    Child sim = start_program(
        "bcnav-sim",
        {"--domain", d, "--clock", "lockstep", "--world", "train_open_square", "--duration", "10",
         "--peer-wait", "60", "--min-readers", "2", "--print-every", "0"},
        temp_path("record_sim.log"));
    record_controller_rc_ = controller.wait(120s);
    record_log_ = read_file(temp_path("record_controller.log"));
    sim.wait(30s);
    std::this_thread::sleep_for(500ms);  // the last samples in flight
    recorder.signal(SIGINT);
    if (recorder.wait(30s) != 0) {
      throw std::runtime_error("bcnav-record did not stop cleanly: " +
                               read_file(temp_path("record.log")));
    }
    std::printf("%s", read_file(temp_path("record.log")).c_str());
  }
  void SetUp() override { ASSERT_TRUE(setup_error_.empty()) << "recording: " << setup_error_; }
  static std::string path_;
  static std::optional<int> record_controller_rc_;
  static RecordingCheck check_;
  static std::string setup_error_;
  static std::string record_log_;
};
std::string ReplayTest::record_log_;
std::string ReplayTest::setup_error_;
std::string ReplayTest::path_;
std::optional<int> ReplayTest::record_controller_rc_;
RecordingCheck ReplayTest::check_;

struct ToolRun {
  std::optional<int> rc;
  std::string out;
};

ToolRun run_tool(const std::string& program, const std::vector<std::string>& args,
                 const std::string& tag, std::chrono::seconds timeout = 300s) {
  const std::string log = temp_path(tag + ".log");
  Child p = start_program(program, args, log);
  ToolRun r;
  r.rc = p.wait(timeout);
  r.out = read_file(log);
  return r;
}

TEST_F(ReplayTest, RecordingHoldsTheRun) {
  ASSERT_EQ(record_controller_rc_, 0) << record_log_;
  // Every tick from 0, each with all its samples, and an answer to each.
  EXPECT_EQ(check_.first_tick, 0);
  EXPECT_EQ(check_.ticks, 200);
  EXPECT_EQ(check_.incomplete, 0);
  EXPECT_EQ(check_.drives, 200);
  const std::string stats = read_file(temp_path("record_controller.json"));
  EXPECT_EQ(json_int(stats, "ticks"), 200) << stats;
  const ToolRun info = run_tool("bcnav-replay", {"info", path_}, "info", 60s);
  EXPECT_EQ(info.rc, 0) << info.out;
  // 200 ticks: a SimTick, a scan and a pose each (one more of each for every tick the
  // simulation resent), a frame every other tick, and exactly one drive command per tick.
  auto count = [&](const std::string& topic, const std::string& type) -> long long {
    std::smatch m;
    if (!std::regex_search(info.out, m, std::regex(topic + R"(\s+)" + type + R"(\s+([0-9]+)\s)"))) {
      return -1;
    }
    return std::stoll(m[1].str());
  };
  EXPECT_EQ(count("bcnav/drive", "bcnav::msg::DriveCommand"), 200) << info.out;
  const long long ticks = count("bcnav/clock", "bcnav::msg::SimTick");
  EXPECT_GE(ticks, 200) << info.out;
  EXPECT_LE(ticks, 203) << info.out;
  // The clock is transient local: a SimTick from before this reader matched may be there too.
  EXPECT_GE(count("bcnav/scan", "bcnav::msg::LaserScan"), 200) << info.out;
  EXPECT_GE(count("bcnav/pose", "bcnav::msg::Pose2D"), 200) << info.out;
  EXPECT_GE(count("bcnav/camera", "bcnav::msg::CameraFrame"), 100) << info.out;
  EXPECT_GE(count("bcnav/status", "bcnav::msg::ControllerStatus"), 9) << info.out;
  EXPECT_NE(info.out.find("damage:      none"), std::string::npos) << info.out;
}

TEST_F(ReplayTest, ControllerReplayIsBitForBit) {
  const std::string stats = temp_path("replay_same.json");
  const ToolRun r =
      run_tool("bcnav-controller",
               with({"--hal", "replay", "--recording", path_, "--seed", "1", "--stats", stats},
                    kControllerOptions),
               "replay_same");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("replay: 200 ticks, 200 commands compared, 0 divergences"),
            std::string::npos)
      << r.out;
  const std::string json = read_file(stats);
  EXPECT_NE(json.find("\"replay\": {\"ticks\": 200, \"compared\": 200, \"divergences\": 0"),
            std::string::npos)
      << json;
  // The same commands as the recorded run computed (its FNV digest over every command).
  const std::regex digest("\"drive_digest\": \"([0-9a-f]+)\"");
  std::smatch a, b;
  const std::string original = read_file(temp_path("record_controller.json"));
  ASSERT_TRUE(std::regex_search(original, a, digest));
  ASSERT_TRUE(std::regex_search(json, b, digest));
  EXPECT_EQ(a[1].str(), b[1].str());
}

TEST_F(ReplayTest, AnotherSeedDivergesWithTickAndField) {
  const std::string stats = temp_path("replay_seed.json");
  const ToolRun r =
      run_tool("bcnav-controller",
               with({"--hal", "replay", "--recording", path_, "--seed", "4", "--stats", stats},
                    kControllerOptions),
               "replay_seed");
  EXPECT_EQ(r.rc, 3) << r.out;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      r.out, m,
      std::regex(R"(replay: first divergence at tick ([0-9]+): (linear_mps|angular_rps|flags) )"
                 R"(recorded (\S+) replayed (\S+))")))
      << r.out;
  EXPECT_NE(m[3].str(), m[4].str());
  EXPECT_NE(read_file(stats).find("\"first_divergence\": {\"tick\": " + m[1].str()),
            std::string::npos)
      << read_file(stats);
}

// With its recorded timing (at 4x): every recorded scan arrives, in order, from tick 0 to the
// last.
TEST_F(ReplayTest, TimedReplayRepublishesEverySensorSample) {
  const int domain = test::test_domain(61);
  std::vector<std::pair<std::int64_t, std::uint32_t>> scans;  // stamp, count
  std::mutex mutex;
  wire::Participant participant({.domain = domain, .name = "replay-test-reader"});
  wire::Reader<msg::LaserScanPubSubType> reader(
      participant, wire::TopicId::kScan,
      [&](const msg::LaserScan& s, const wire::dds::SampleInfo&) {
        std::lock_guard lock(mutex);
        scans.emplace_back(s.header().stamp_ns(), s.count());
      });
  const auto start = std::chrono::steady_clock::now();
  const ToolRun r = run_tool("bcnav-replay",
                             {"dds", path_, "--domain", std::to_string(domain), "--rate", "4",
                              "--topics", "scan", "--min-readers", "1"},
                             "timed");
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(r.rc, 0) << r.out;
  std::this_thread::sleep_for(200ms);
  std::lock_guard lock(mutex);
  // The recording holds 200 ticks (RecordingHoldsTheRun), one scan each, plus resends.
  ASSERT_GE(scans.size(), 200u) << r.out;
  for (std::size_t i = 1; i < scans.size(); ++i) {
    EXPECT_GE(scans[i].first, scans[i - 1].first) << "out of order at " << i;
  }
  EXPECT_EQ(scans.front().first, 0);
  EXPECT_EQ(scans.back().first, 199 * 50'000'000LL);
  EXPECT_GT(scans.front().second, 0u);
  EXPECT_NE(r.out.find("samples published, 0 refused"), std::string::npos) << r.out;
  std::printf("timed replay at 4x: %zu scans in %.2f s of wall time\n", scans.size(), wall_s);
}

// Paced by the samples' stamps (simulation time) rather than by when the recorder received
// them: the replay sleeps until each sample is due, so no scan may arrive earlier than its
// stamp offset divided by --rate (less the first one's delivery delay). The lockstep run it was
// recorded from ran faster than real time, so log-time pacing would break that bound.
TEST_F(ReplayTest, TimedReplayByStampsKeepsSimulationTime) {
  constexpr double kRate = 4.0;
  // The recording's own pace: log-time span of its scans against their stamp span.
  std::int64_t stamp0 = -1, stamp1 = 0;
  std::uint64_t log0 = 0, log1 = 0;
  hal::replay::McapSource file(path_);
  file.read([&](const hal::replay::RecordedMessage& m) {
    if (m.topic != "bcnav/scan") return true;
    msg::LaserScanPubSubType type;
    msg::LaserScan scan;
    hal::replay::decode_cdr(type, path_, m, scan);
    if (stamp0 < 0) {
      stamp0 = scan.header().stamp_ns();
      log0 = m.log_time_ns;
    }
    stamp1 = scan.header().stamp_ns();
    log1 = m.log_time_ns;
    return true;
  });
  const double stamp_span_s = static_cast<double>(stamp1 - stamp0) * 1e-9;
  const double log_span_s = static_cast<double>(log1 - log0) * 1e-9;
  if (log_span_s > 0.8 * stamp_span_s) {
    GTEST_SKIP() << "the recorded lockstep run was not faster than real time (" << log_span_s
                 << " s of log time for " << stamp_span_s << " s of stamps): the pacing "
                 << "clocks cannot be told apart";
  }

  const int domain = test::test_domain(62);
  std::vector<std::pair<std::int64_t, std::chrono::steady_clock::time_point>> scans;
  std::mutex mutex;
  wire::Participant participant({.domain = domain, .name = "replay-test-reader"});
  wire::Reader<msg::LaserScanPubSubType> reader(
      participant, wire::TopicId::kScan,
      [&](const msg::LaserScan& s, const wire::dds::SampleInfo&) {
        std::lock_guard lock(mutex);
        scans.emplace_back(s.header().stamp_ns(), std::chrono::steady_clock::now());
      });
  const ToolRun r = run_tool("bcnav-replay",
                             {"dds", path_, "--domain", std::to_string(domain), "--clock", "stamp",
                              "--rate", "4", "--topics", "scan", "--min-readers", "1"},
                             "timed_stamp");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("paced by stamps, 0 clock restart(s)"), std::string::npos) << r.out;
  std::this_thread::sleep_for(200ms);
  std::lock_guard lock(mutex);
  ASSERT_GE(scans.size(), 200u) << r.out;
  const auto t0 = scans.front().second;
  int early = 0;
  for (std::size_t i = 1; i < scans.size(); ++i) {
    EXPECT_GE(scans[i].first, scans[i - 1].first) << "out of order at " << i;
    const double due_s = static_cast<double>(scans[i].first - scans.front().first) * 1e-9 / kRate;
    const double got_s = std::chrono::duration<double>(scans[i].second - t0).count();
    if (got_s < due_s - 0.1) ++early;
  }
  EXPECT_EQ(early, 0) << "scans arrived before their stamps were due at x" << kRate;
  const double wall_s = std::chrono::duration<double>(scans.back().second - t0).count();
  std::printf(
      "stamp-paced replay at x4: %zu scans over %.2f s (stamps %.2f s / 4 = %.2f s; "
      "log time %.2f s / 4 = %.2f s)\n",
      scans.size(), wall_s, stamp_span_s, stamp_span_s / kRate, log_span_s, log_span_s / kRate);
}

TEST_F(ReplayTest, ReplayToolDrivesAnUnchangedLockstepController) {
  const int domain = test::test_domain(59);
  Child controller = start_program("bcnav-controller",
                                   with({"--domain", std::to_string(domain), "--clock", "lockstep",
                                         "--duration", "10", "--seed", "1"},
                                        kControllerOptions),
                                   temp_path("tool_controller.log"));
  const ToolRun r = run_tool(
      "bcnav-replay",
      {"dds", path_, "--lockstep", "--domain", std::to_string(domain), "--peer-wait", "30"},
      "tool_lockstep");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("replay: 200 ticks, 200 commands compared, 0 divergences"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(controller.wait(60s), 0) << read_file(temp_path("tool_controller.log"));
}

TEST_F(ReplayTest, DamagedAndMissingFilesAreClearErrors) {
  const ToolRun missing =
      run_tool("bcnav-controller", {"--hal", "replay", "--recording", temp_path("nope.mcap")},
               "replay_missing", 60s);
  EXPECT_EQ(missing.rc, 2) << missing.out;
  EXPECT_NE(missing.out.find("nope.mcap"), std::string::npos) << missing.out;
  const ToolRun info =
      run_tool("bcnav-replay", {"info", temp_path("nope.mcap")}, "info_missing", 60s);
  EXPECT_EQ(info.rc, 1) << info.out;

  // The recording cut in half, as a killed recorder leaves it: damage reported, still readable.
  const std::string whole = read_file(path_);
  const std::string cut = temp_path("cut.mcap");
  {
    std::ofstream out(cut, std::ios::binary);
    out.write(whole.data(), static_cast<std::streamsize>(whole.size() / 2));
  }
  const ToolRun damaged = run_tool("bcnav-replay", {"info", cut}, "info_cut", 60s);
  EXPECT_EQ(damaged.rc, 2) << damaged.out;
  EXPECT_NE(damaged.out.find("at offset"), std::string::npos) << damaged.out;
}

}  // namespace
}  // namespace bcnav
