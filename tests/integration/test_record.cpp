// bcnav-record against the real simulation: what it records is what was published (counted by
// bcnav-sim, decoded independently by Node.js with @mcap/core and the embedded IDL schemas,
// compared field by field with what this test received itself); a recorder killed with SIGKILL
// leaves complete chunks that the project's reader recovers; topic selection; a domain with
// nothing on it.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bcnav_msgs/LaserScanPubSubTypes.h"
#include "bcnav_msgs/Pose2DPubSubTypes.h"
#include "bcnav_msgs/SimTickPubSubTypes.h"
#include "idl/mcap/mcap.hpp"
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

// The Node.js check (tests/js), or the reason it cannot run here.
std::string js_check_unavailable() {
  const std::filesystem::path js = std::filesystem::path(BCNAV_SOURCE_DIR) / "tests" / "js";
  if (std::system("node --version >/dev/null 2>&1") != 0) return "node is not installed";
  if (!std::filesystem::exists(js / "node_modules" / "@mcap" / "core")) {
    return "tests/js/node_modules is missing (tools/setup.sh installs it)";
  }
  return "";
}

int run_js_check(const std::string& file, const std::string& expect, const std::string& log) {
  const std::string script = std::string(BCNAV_SOURCE_DIR) + "/tests/js/check_mcap.mjs";
  const std::string cmd = "node '" + script + "' '" + file + "'" +
                          (expect.empty() ? "" : " --expect '" + expect + "'") + " >'" + log +
                          "' 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

struct ScanSeen {
  std::int64_t stamp_ns;
  std::uint32_t count;
  float first;
  float middle;
};
struct PoseSeen {
  std::int64_t stamp_ns;
  double x;
  double yaw;
};

TEST(Record, LockstepRunIsRecordedCompletelyAndDecodesIndependently) {
  const int domain = test::test_domain();
  const std::string dir = temp_path("record_lockstep");
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/run.mcap";
  const std::string d = std::to_string(domain);

  // Start order, as for any complete recording of a lockstep run: the recorder, the peer that
  // answers ticks (here the drive script, which waits for the simulation), this test's own
  // readers, then the simulation, which holds tick 0 until every sensor topic has all three
  // readers (--min-readers): the recording must then hold every sample, from tick 0 on.
  Child rec = start_program(
      "bcnav-record", {"-o", file, "--domain", d, "--stats", dir + "/rec.json"}, dir + "/rec.log");
  Child peer =
      start_program("bcnav-drive-script", {"--domain", d, "--duration", "6", "--timeout", "60"},
                    dir + "/peer.log");
  ASSERT_TRUE(log_shows(dir + "/rec.log", {"recording bcnav/drive"}, 20s))
      << read_file(dir + "/rec.log");

  // What this test receives itself, to compare with what Node.js decodes from the file.
  std::mutex mutex;
  std::map<std::uint64_t, ScanSeen> scans;
  std::map<std::uint64_t, PoseSeen> poses;
  wire::Participant participant({.domain = domain, .name = "record-test"});
  wire::Reader<msg::LaserScanPubSubType> scan_reader(
      participant, wire::TopicId::kScan,
      [&](const msg::LaserScan& s, const wire::dds::SampleInfo&) {
        std::lock_guard lock(mutex);
        scans[s.header().seq()] = {s.header().stamp_ns(), s.count(), s.ranges_m()[0],
                                   s.ranges_m()[s.count() / 2]};
      });
  wire::Reader<msg::Pose2DPubSubType> pose_reader(
      participant, wire::TopicId::kPose, [&](const msg::Pose2D& p, const wire::dds::SampleInfo&) {
        std::lock_guard lock(mutex);
        poses[p.header().seq()] = {p.header().stamp_ns(), p.x_m(), p.yaw_rad()};
      });
  wire::Reader<msg::SimTickPubSubType> clock_reader(
      participant, wire::TopicId::kClock, [](const msg::SimTick&, const wire::dds::SampleInfo&) {});

  Child sim = start_program("bcnav-sim",
                            {"--clock", "lockstep", "--domain", d, "--duration", "6", "--peer-wait",
                             "60", "--min-readers", "3", "--rate", "30", "--camera-rate", "30",
                             "--quiet", "--stats", dir + "/sim.json"},
                            dir + "/sim.log");
  ASSERT_EQ(peer.wait(120s), 0) << read_file(dir + "/peer.log");
  ASSERT_EQ(sim.wait(30s), 0) << read_file(dir + "/sim.log");
  std::this_thread::sleep_for(1s);
  rec.signal(SIGINT);
  ASSERT_EQ(rec.wait(30s), 0) << read_file(dir + "/rec.log");

  const std::string sim_stats = read_file(dir + "/sim.json");
  const std::string rec_stats = read_file(dir + "/rec.json");
  const std::string rec_log = read_file(dir + "/rec.log");
  std::printf("%s\n", rec_log.c_str());

  // Exact counts: the simulation's own count of what it published against the file's.
  mcap::Reader reader(file);
  const mcap::Summary summary = reader.summarize();
  EXPECT_TRUE(summary.finished);
  EXPECT_TRUE(summary.damage.empty());
  std::map<std::string, std::uint64_t> in_file;
  for (const auto& c : summary.channels) in_file[c.channel.topic] = c.messages;
  const long long sim_scans = json_int(sim_stats, "scan");
  const long long sim_frames = json_int(sim_stats, "camera");
  ASSERT_GT(sim_scans, 150);  // 6 s at 30 Hz
  EXPECT_EQ(static_cast<long long>(in_file["bcnav/scan"]), sim_scans);
  EXPECT_EQ(static_cast<long long>(in_file["bcnav/camera"]), sim_frames);
  EXPECT_EQ(in_file["bcnav/pose"], in_file["bcnav/scan"]);
  // One command per tick, recorded from the first: the peer answers every tick.
  EXPECT_EQ(in_file["bcnav/drive"], in_file["bcnav/clock"]);
  EXPECT_EQ(rec_log.find("lost:"), std::string::npos) << "the recorder saw samples lost";

  // Every channel carries an omgidl schema and CDR.
  for (const auto& c : summary.channels) {
    EXPECT_EQ(c.channel.message_encoding, "cdr") << c.channel.topic;
    const mcap::Schema* s = reader.schema(c.channel.schema_id);
    ASSERT_NE(s, nullptr) << c.channel.topic;
    EXPECT_EQ(s->encoding, "omgidl");
    EXPECT_NE(s->data.find("struct"), std::string::npos);
  }

  // In CI the set-up script installs the Node.js check, so there it must run.
  const std::string why = js_check_unavailable();
  if (!why.empty() && std::getenv("CI") != nullptr) FAIL() << "independent check missing: " << why;
  if (!why.empty()) GTEST_SKIP() << "independent check not run: " << why;
  std::ostringstream expect;
  expect.precision(17);
  {
    std::lock_guard lock(mutex);
    ASSERT_GT(scans.size(), 150u);
    expect << "{\"counts\": {\"bcnav/scan\": " << in_file["bcnav/scan"]
           << ", \"bcnav/pose\": " << in_file["bcnav/pose"] << "}, \"messages\": [";
    bool first = true;
    for (const auto& [seq, s] : scans) {
      expect << (first ? "" : ",") << "{\"topic\": \"bcnav/scan\", \"seq\": " << seq
             << ", \"fields\": {\"header.stamp_ns\": " << s.stamp_ns << ", \"count\": " << s.count
             << ", \"ranges_m.0\": " << s.first << ", \"ranges_m." << s.count / 2
             << "\": " << s.middle << "}}";
      first = false;
    }
    for (const auto& [seq, p] : poses) {
      expect << ",{\"topic\": \"bcnav/pose\", \"seq\": " << seq
             << ", \"fields\": {\"header.stamp_ns\": " << p.stamp_ns << ", \"x_m\": " << p.x
             << ", \"yaw_rad\": " << p.yaw << "}}";
    }
    expect << "]}\n";
  }
  std::ofstream(dir + "/expect.json") << expect.str();
  EXPECT_EQ(run_js_check(file, dir + "/expect.json", dir + "/js.log"), 0)
      << read_file(dir + "/js.log");
  std::printf("%s", read_file(dir + "/js.log").c_str());
}

TEST(Record, KilledRecorderLeavesCompleteChunksThatAreRecovered) {
  const int domain = test::test_domain();
  const std::string dir = temp_path("record_killed");
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/killed.mcap";
  const std::string d = std::to_string(domain);
  Child sim = start_program("bcnav-sim", {"--clock", "realtime", "--domain", d, "--quiet"},
                            dir + "/sim.log");
  Child rec = start_program("bcnav-record", {"-o", file, "--domain", d}, dir + "/rec.log");
  ASSERT_TRUE(log_shows(dir + "/rec.log", {"recording bcnav/scan"}, 20s))
      << read_file(dir + "/rec.log");
  std::this_thread::sleep_for(4s);
  rec.signal(SIGKILL);
  ASSERT_EQ(rec.wait(10s), -SIGKILL);
  sim.signal(SIGTERM);
  sim.wait(10s);

  mcap::Reader reader(file);
  std::uint64_t scans = 0;
  std::uint64_t decoded = 0;
  reader.read([&](const mcap::MessageView& m) {
    const mcap::Channel* c = reader.channel(m.channel_id);
    if (c == nullptr || c->topic != "bcnav/scan") return true;
    ++scans;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(
        static_cast<std::uint32_t>(m.data.size()));
    std::copy(m.data.begin(), m.data.end(), payload.data);
    payload.length = static_cast<std::uint32_t>(m.data.size());
    msg::LaserScan s;
    if (msg::LaserScanPubSubType().deserialize(&payload, &s) && s.count() > 0 &&
        s.count() <= s.ranges_m().size()) {
      ++decoded;
    }
    return true;
  });
  const mcap::Summary summary = mcap::Reader(file).summarize();
  std::printf("killed after 4 s: %llu messages recovered (%llu scans), damage: %s\n",
              static_cast<unsigned long long>(summary.messages),
              static_cast<unsigned long long>(scans),
              summary.damage.empty() ? "none" : summary.damage.front().what.c_str());
  EXPECT_FALSE(summary.finished);  // no summary, no footer: it never closed
  EXPECT_FALSE(summary.damage.empty());
  // Chunks close every second of log time, so at most the last ~1 s of the 4 s is lost.
  EXPECT_GE(scans, 40u);
  EXPECT_EQ(decoded, scans);
}

TEST(Record, OnlyTheChosenTopics) {
  const int domain = test::test_domain();
  const std::string dir = temp_path("record_topics");
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/topics.mcap";
  const std::string d = std::to_string(domain);
  Child sim = start_program("bcnav-sim", {"--clock", "realtime", "--domain", d, "--quiet"},
                            dir + "/sim.log");
  Child rec = start_program(
      "bcnav-record",
      {"-o", file, "--domain", d, "--topics", "bcnav/scan,bcnav/pose", "--duration", "3"},
      dir + "/rec.log");
  ASSERT_EQ(rec.wait(30s), 0) << read_file(dir + "/rec.log");
  sim.signal(SIGTERM);
  sim.wait(10s);
  const mcap::Summary summary = mcap::Reader(file).summarize();
  std::set<std::string> topics;
  for (const auto& c : summary.channels) topics.insert(c.channel.topic);
  EXPECT_EQ(topics, (std::set<std::string>{"bcnav/pose", "bcnav/scan"}));
  EXPECT_GT(summary.messages, 20u);
}

TEST(Record, NothingOnTheDomainIsAClearErrorNotAHang) {
  const int domain = test::test_domain();
  const std::string dir = temp_path("record_empty");
  std::filesystem::create_directories(dir);
  const auto start = std::chrono::steady_clock::now();
  Child rec =
      start_program("bcnav-record",
                    {"-o", dir + "/empty.mcap", "--domain", std::to_string(domain), "--wait", "2"},
                    dir + "/rec.log");
  EXPECT_EQ(rec.wait(20s), 1);
  EXPECT_LT(std::chrono::steady_clock::now() - start, 10s);
  EXPECT_NE(
      read_file(dir + "/rec.log").find("no topic appeared on domain " + std::to_string(domain)),
      std::string::npos)
      << read_file(dir + "/rec.log");
}

}  // namespace
}  // namespace bcnav
