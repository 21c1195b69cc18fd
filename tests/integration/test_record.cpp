// bcnav-record against the real simulation: what it records is what was published (counted by
// bcnav-sim, decoded independently by Node.js with @mcap/core and the embedded IDL schemas,
// compared field by field with what this test received itself); a recorder killed with SIGKILL
// leaves complete chunks that the project's reader recovers; a recorder whose disk fills up
// stops with a clear error and leaves complete chunks, while the simulation and the controller
// drive on; topic selection; a domain with nothing on it.
#include <gtest/gtest.h>
#include <sys/mount.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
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
  wire::ParticipantOptions options;
  options.domain = domain;
  options.name = "record-test";
  wire::Participant participant(options);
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

// A small tmpfs mounted on a folder for as long as it lives (unmounted however the test ends).
class SmallDisk {
 public:
  SmallDisk(const std::string& dir, const std::string& size) : dir_(dir) {
    std::filesystem::create_directories(dir);
    const std::string options = "size=" + size;
    if (mount("bcnav-test-disk", dir.c_str(), "tmpfs", 0, options.c_str()) != 0) {
      error_ = std::string("cannot mount a tmpfs on ") + dir + ": " + std::strerror(errno) +
               " (needs root or CAP_SYS_ADMIN)";
    }
  }
  ~SmallDisk() {
    if (error_.empty()) umount2(dir_.c_str(), MNT_DETACH);
  }
  SmallDisk(const SmallDisk&) = delete;
  SmallDisk& operator=(const SmallDisk&) = delete;
  const std::string& error() const { return error_; }

 private:
  std::string dir_;
  std::string error_;
};

TEST(Record, AFullDiskStopsTheRecorderWithAClearErrorAndKeepsCompleteChunks) {
  const std::string dir = temp_path("record_full");
  SmallDisk disk(dir + "/disk", "8m");
  if (!disk.error().empty()) GTEST_SKIP() << disk.error();
  const std::string file = dir + "/disk/full.mcap";
  const std::string d = std::to_string(test::test_domain());
  // Real time, the whole stack: the recorder must be the only one to notice the full disk.
  Child sim = start_program(
      "bcnav-sim", {"--clock", "realtime", "--domain", d, "--quiet", "--stats", dir + "/sim.json"},
      dir + "/sim.log");
  Child controller = start_program("bcnav-controller",
                                   {"--clock", "realtime", "--domain", d, "--print-every", "0",
                                    "--stats", dir + "/controller.json"},
                                   dir + "/controller.log");
  // Uncompressed, the camera alone is 2 MB/s: 8 MiB fill up within seconds.
  Child rec = start_program(
      "bcnav-record",
      {"-o", file, "--domain", d, "--compression", "none", "--stats", dir + "/rec.json"},
      dir + "/rec.log");
  const auto started = std::chrono::steady_clock::now();
  const std::optional<int> rc = rec.wait(120s);
  const double took =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  ASSERT_TRUE(rc.has_value()) << "bcnav-record did not stop on a full disk\n" << rec.log_tail(20);
  const std::string rec_log = read_file(dir + "/rec.log");
  std::printf("%s\n", rec_log.c_str());
  EXPECT_EQ(*rc, 1) << rec_log;
  EXPECT_NE(rec_log.find("cannot write " + file + ": No space left on device"), std::string::npos)
      << rec_log;

  // The others drive on: still running a while after, and stopping cleanly when asked.
  std::this_thread::sleep_for(2s);
  EXPECT_FALSE(sim.poll()) << "bcnav-sim stopped: " << sim.describe_status() << sim.log_tail();
  EXPECT_FALSE(controller.poll()) << "bcnav-controller stopped: " << controller.describe_status()
                                  << controller.log_tail();
  controller.signal(SIGINT);
  EXPECT_EQ(controller.wait(30s), 0) << controller.log_tail();
  sim.signal(SIGINT);
  EXPECT_EQ(sim.wait(30s), 0) << sim.log_tail();
  const std::string cstats = read_file(dir + "/controller.json");
  // Held at start-up until discovery matched (as in ControllerRealtime), never after.
  EXPECT_LE(json_int(cstats, "failsafe_events"), 2) << cstats << controller.log_tail();

  // The file: every complete chunk reads, every scan in it decodes, and it ends where the last
  // complete chunk ends (the one that did not fit was cut off).
  const std::string stats = read_file(dir + "/rec.json");
  mcap::Reader reader(file);
  std::uint64_t messages = 0;
  std::uint64_t scans = 0;
  std::uint64_t decoded = 0;
  reader.read([&](const mcap::MessageView& m) {
    ++messages;
    const mcap::Channel* c = reader.channel(m.channel_id);
    if (c == nullptr || c->topic != "bcnav/scan") return true;
    ++scans;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(
        static_cast<std::uint32_t>(m.data.size()));
    std::copy(m.data.begin(), m.data.end(), payload.data);
    payload.length = static_cast<std::uint32_t>(m.data.size());
    msg::LaserScan scan;
    if (msg::LaserScanPubSubType().deserialize(&payload, &scan) && scan.count() > 0 &&
        scan.count() <= scan.ranges_m().size()) {
      ++decoded;
    }
    return true;
  });
  const mcap::Summary summary = mcap::Reader(file).summarize();
  const auto size = std::filesystem::file_size(file);
  std::printf(
      "[record-enospc] disk full after %.1f s: %llu messages in %llu complete chunks (%llu scans) "
      "kept in %llu bytes of 8 MiB; damage: %s\n",
      took, static_cast<unsigned long long>(messages),
      static_cast<unsigned long long>(summary.chunks), static_cast<unsigned long long>(scans),
      static_cast<unsigned long long>(size),
      summary.damage.empty() ? "none" : summary.damage.front().what.c_str());
  EXPECT_FALSE(summary.finished);  // no room for the summary: it reads like a killed recording
  ASSERT_EQ(summary.damage.size(), 1u) << summary.damage.front().what;
  EXPECT_EQ(summary.damage.front().offset, size) << summary.damage.front().what;
  EXPECT_GE(summary.chunks, 4u);  // 1 MiB chunks in 8 MiB
  EXPECT_EQ(summary.messages, messages);
  EXPECT_GT(scans, 20u);
  EXPECT_EQ(decoded, scans);
  // What the recorder says it kept is what is there.
  EXPECT_EQ(json_int(stats, "messages_on_disk"), static_cast<long long>(messages)) << stats;
  EXPECT_EQ(json_int(stats, "bytes_on_disk"), static_cast<long long>(size)) << stats;
  EXPECT_NE(rec_log.find("(kept " + std::to_string(messages) + " messages"), std::string::npos)
      << rec_log;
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
