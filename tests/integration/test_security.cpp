// DDS-Security on the bcnav wire (--secure DIR), end to end over the real programs, with a
// folder made by tools/make-secure-dir.sh in the test's own temporary folder:
//  - bcnav-sim and bcnav-controller, both secure, drive a lockstep run;
//  - a participant without an identity (this test's own plain one) receives no camera frame
//    and its drive commands never reach the simulation (the robot does not move), where the
//    same participant against a simulation without --secure does both (the control);
//  - the read-only inspector identity: bcnav-topic echo works, its drive writer is refused
//    (and the controller identity's is not);
//  - a recording made with security on (bcnav-record --secure) replays with bcnav-replay
//    --secure to a secure controller, without a divergence;
//  - bcnav-experiment --protocol smoke --secure DIR passes;
//  - a missing file of the folder is a clear error naming it;
//  - the cost of security on the lockstep tick rate and the camera-frame latency, measured
//    side by side with security off, printed with a "[security]" prefix (figures, no bound).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "bcnav_msgs/CameraFramePubSubTypes.h"
#include "bcnav_msgs/DriveCommandPubSubTypes.h"
#include "bcnav_msgs/Pose2DPubSubTypes.h"
#include "hal/common/monotonic.hpp"
#include "idl/wire/endpoints.hpp"
#include "idl/wire/participant.hpp"
#include "tests/support/programs.hpp"

namespace bcnav {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using test::json_int;
using test::log_shows;
using test::read_file;
using test::start_program;
using test::temp_path;
using tools::Child;

// A fresh secure folder made by the script (nothing of it is committed).
std::string make_secure_dir(const std::string& name) {
  const std::string dir = temp_path(name);
  fs::remove_all(dir);
  const std::string log = dir + ".log";
  const std::string cmd = "'" + std::string(BCNAV_SOURCE_DIR) + "/tools/make-secure-dir.sh' '" +
                          dir + "' --bin '" + test::bin_dir() + "' >'" + log + "' 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    throw std::runtime_error("tools/make-secure-dir.sh failed: " + read_file(log));
  }
  return dir;
}

struct Xy {
  double x = 0, y = 0;
};
// The robot's positions in bcnav-sim's status lines ("x=.. y=.."), first to last.
std::vector<Xy> poses_in_log(const std::string& log) {
  std::vector<Xy> out;
  const std::string text = read_file(log);
  const std::regex re(R"(x=(-?[0-9.]+) y=(-?[0-9.]+))");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator();
       ++it) {
    out.push_back({std::stod((*it)[1].str()), std::stod((*it)[2].str())});
  }
  return out;
}

double distance(const Xy& a, const Xy& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

struct IntruderResult {
  int frames = 0;          // camera frames the plain participant received
  long long received = 0;  // drive commands the simulation received (its --stats)
  double moved_m = -1;     // the robot's displacement over the run (the simulation's log)
  std::string sim_log;
};

// A real-time bcnav-sim (with --secure `secure_dir`, or without), and this test's own plain
// participant - no identity - reading the camera and writing drive commands straight ahead.
IntruderResult run_intruder(const std::string& secure_dir, const std::string& tag) {
  const int domain = test::test_domain(static_cast<int>(tag.size()));
  const std::string d = std::to_string(domain);
  std::vector<std::string> args{
      "--clock", "realtime",      "--domain", d,         "--duration",
      "6",       "--print-every", "0.5",      "--stats", temp_path(tag + "_sim.json")};
  if (!secure_dir.empty()) args.insert(args.end(), {"--secure", secure_dir});
  const std::string sim_log = temp_path(tag + "_sim.log");
  Child sim = start_program("bcnav-sim", args, sim_log);

  std::atomic<int> frames{0};
  {
    wire::Participant intruder({.domain = domain, .name = "intruder"});
    wire::Reader<msg::CameraFramePubSubType> camera(
        intruder, wire::TopicId::kCamera,
        [&](const msg::CameraFrame&, const wire::dds::SampleInfo&) { ++frames; });
    wire::Writer<msg::DriveCommandPubSubType> drive(intruder, wire::TopicId::kDrive);
    const auto until = std::chrono::steady_clock::now() + 5s;
    while (std::chrono::steady_clock::now() < until && !sim.poll()) {
      drive.publish([](msg::DriveCommand& c) {
        c.header().stamp_ns(hal::monotonic_ns());
        c.linear_mps(0.4);
        c.angular_rps(0.0);
        c.session(0x5eed);
        c.answers_tick(0);
        c.flags(0);
      });
      std::this_thread::sleep_for(50ms);
    }
  }
  IntruderResult r;
  r.frames = frames.load();
  const auto rc = sim.wait(30s);
  r.sim_log = read_file(sim_log);
  if (rc != 0) return r;
  r.received = json_int(read_file(temp_path(tag + "_sim.json")), "received");
  const std::vector<Xy> poses = poses_in_log(sim_log);
  if (poses.size() >= 2) r.moved_m = distance(poses.front(), poses.back());
  return r;
}

TEST(Security, UnauthenticatedParticipantCanNeitherSeeNorDrive) {
  // The control: without --secure the same participant sees the camera and moves the robot,
  // and the simulation says so at start-up.
  const IntruderResult open = run_intruder("", "open");
  EXPECT_GT(open.frames, 10) << open.sim_log;
  EXPECT_GT(open.received, 10) << open.sim_log;
  EXPECT_GT(open.moved_m, 0.3) << open.sim_log;
  EXPECT_NE(open.sim_log.find("DDS security off: anyone on domain"), std::string::npos)
      << open.sim_log;

  const std::string dir = make_secure_dir("secure_intruder");
  const IntruderResult secure = run_intruder(dir, "secured");
  EXPECT_EQ(secure.frames, 0) << secure.sim_log;
  EXPECT_EQ(secure.received, 0) << secure.sim_log;
  EXPECT_GE(secure.moved_m, 0.0) << "no pose in the log\n" << secure.sim_log;
  EXPECT_LT(secure.moved_m, 1e-3) << secure.sim_log;
  EXPECT_EQ(secure.sim_log.find("DDS security off"), std::string::npos) << secure.sim_log;
  std::printf(
      "[security] intruder: open %d frames, %lld commands, moved %.2f m; secure %d frames, "
      "%lld commands, moved %.3f m\n",
      open.frames, open.received, open.moved_m, secure.frames, secure.received, secure.moved_m);
}

TEST(Security, SecureSimulationAndControllerDriveInLockstep) {
  const std::string dir = make_secure_dir("secure_drive");
  const std::string d = std::to_string(test::test_domain(3));
  Child controller = start_program("bcnav-controller",
                                   {"--secure", dir, "--domain", d, "--clock", "lockstep",
                                    "--duration", "5", "--mode", "train-laser", "--cells", "b8",
                                    "--print-every", "0", "--stats", temp_path("drive_ctl.json")},
                                   temp_path("drive_ctl.log"));
  Child sim = start_program(
      "bcnav-sim",
      {"--secure", dir, "--domain", d, "--clock", "lockstep", "--duration", "5", "--peer-wait",
       "60", "--print-every", "1", "--stats", temp_path("drive_sim.json")},
      temp_path("drive_sim.log"));
  ASSERT_EQ(sim.wait(180s), 0) << read_file(temp_path("drive_sim.log"));
  ASSERT_EQ(controller.wait(60s), 0) << read_file(temp_path("drive_ctl.log"));
  const std::string stats = read_file(temp_path("drive_sim.json"));
  EXPECT_EQ(json_int(stats, "ticks"), 100) << stats;
  EXPECT_GE(json_int(stats, "accepted"), 100) << stats;
  EXPECT_EQ(json_int(read_file(temp_path("drive_ctl.json")), "ticks"), 100);
  const std::vector<Xy> poses = poses_in_log(temp_path("drive_sim.log"));
  ASSERT_GE(poses.size(), 2u);
  EXPECT_GT(distance(poses.front(), poses.back()), 0.05) << "the laser policy drove nowhere";
  EXPECT_EQ(read_file(temp_path("drive_ctl.log")).find("DDS security off"), std::string::npos);
}

TEST(Security, InspectorEchoesButItsDriveWriterIsRefused) {
  const std::string dir = make_secure_dir("secure_inspector");
  const int domain = test::test_domain(5);
  const std::string d = std::to_string(domain);
  Child sim = start_program("bcnav-sim",
                            {"--secure", dir, "--domain", d, "--clock", "realtime", "--duration",
                             "40", "--print-every", "0"},
                            temp_path("inspector_sim.log"));
  const std::string echo_log = temp_path("inspector_echo.log");
  Child echo = start_program(
      "bcnav-topic",
      {"echo", "bcnav/pose", "--secure", dir, "--domain", d, "--once", "--timeout", "20"},
      echo_log);
  ASSERT_EQ(echo.wait(60s), 0) << read_file(echo_log);
  EXPECT_NE(read_file(echo_log).find("x_m"), std::string::npos) << read_file(echo_log);
  // Without --secure, bcnav-topic sees nothing of the secure domain.
  const std::string blind_log = temp_path("inspector_blind.log");
  Child blind = start_program(
      "bcnav-topic", {"echo", "bcnav/pose", "--domain", d, "--once", "--timeout", "3"}, blind_log);
  EXPECT_NE(blind.wait(60s), 0) << read_file(blind_log);

  // The inspector identity may not publish: its drive writer is refused by access control.
  wire::Participant inspector(
      {.domain = domain, .name = "inspector-test", .secure_dir = dir, .identity = "inspector"});
  try {
    wire::Writer<msg::DriveCommandPubSubType> drive(inspector, wire::TopicId::kDrive);
    ADD_FAILURE() << "the inspector's drive writer was created";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("inspector"), std::string::npos) << e.what();
  }
  // It still reads: the pose over the typed reader, as bcnav-topic does over its raw one.
  std::atomic<int> poses{0};
  wire::Reader<msg::Pose2DPubSubType> pose(
      inspector, wire::TopicId::kPose,
      [&](const msg::Pose2D&, const wire::dds::SampleInfo&) { ++poses; });
  // The controller identity's drive writer is accepted and matches the simulation's reader:
  // the refusal above is the permissions', not a broken set-up.
  wire::Participant controller(
      {.domain = domain, .name = "controller-test", .secure_dir = dir, .identity = "controller"});
  wire::Writer<msg::DriveCommandPubSubType> drive(controller, wire::TopicId::kDrive);
  const auto until = std::chrono::steady_clock::now() + 20s;
  while ((drive.current() == 0 || poses.load() == 0) && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(50ms);
  }
  EXPECT_GT(drive.current(), 0);
  EXPECT_GT(poses.load(), 0);
  sim.signal(SIGINT);
  EXPECT_EQ(sim.wait(30s), 0) << read_file(temp_path("inspector_sim.log"));
}

TEST(Security, SecureRecordingReplays) {
  const std::string dir = make_secure_dir("secure_record");
  const std::string file = temp_path("secure_run.mcap");
  const std::vector<std::string> controller_options{
      "--secure", dir,           "--clock", "lockstep", "--duration",    "5", "--seed", "1",
      "--mode",   "train-laser", "--cells", "b8",       "--print-every", "0"};
  {
    const std::string d = std::to_string(test::test_domain(7));
    Child rec = start_program("bcnav-record", {"-o", file, "--domain", d, "--secure", dir},
                              temp_path("secure_rec.log"));
    std::vector<std::string> ctl_args = controller_options;
    ctl_args.insert(ctl_args.end(), {"--domain", d});
    Child controller = start_program("bcnav-controller", ctl_args, temp_path("secure_rec_ctl.log"));
    ASSERT_TRUE(log_shows(
        temp_path("secure_rec.log"),
        {"recording bcnav/drive", "recording bcnav/activations", "recording bcnav/status"}, 60s))
        << read_file(temp_path("secure_rec.log"));
    std::this_thread::sleep_for(500ms);
    Child sim = start_program(
        "bcnav-sim",
        {"--secure", dir, "--domain", d, "--clock", "lockstep", "--world", "train_open_square",
         "--duration", "5", "--peer-wait", "60", "--min-readers", "2", "--print-every", "0"},
        temp_path("secure_rec_sim.log"));
    // Every process's log when the run does not end: after --peer-wait the simulation
    // publishes tick 0 whether or not its readers matched, and resends it until answered.
    const auto all_logs = [&] {
      return "--- simulation:\n" + sim.log_tail(40) + "--- controller:\n" +
             controller.log_tail(40) + "--- recorder:\n" + rec.log_tail(40);
    };
    ASSERT_EQ(sim.wait(180s), 0) << all_logs();
    ASSERT_EQ(controller.wait(30s), 0) << all_logs();
    std::this_thread::sleep_for(500ms);
    rec.signal(SIGINT);
    ASSERT_EQ(rec.wait(30s), 0) << read_file(temp_path("secure_rec.log"));
  }
  // The recording holds plain CDR (security protects the wire, not the file): the replay reads
  // it and plays the simulation's side, as the sim identity, to an unchanged secure controller.
  const std::string d = std::to_string(test::test_domain(8));
  std::vector<std::string> ctl_args = controller_options;
  ctl_args.insert(ctl_args.end(), {"--domain", d});
  Child controller =
      start_program("bcnav-controller", ctl_args, temp_path("secure_replay_ctl.log"));
  const std::string replay_log = temp_path("secure_replay.log");
  Child replay = start_program(
      "bcnav-replay",
      {"dds", file, "--lockstep", "--secure", dir, "--domain", d, "--peer-wait", "60"}, replay_log);
  ASSERT_EQ(replay.wait(300s), 0) << read_file(replay_log);
  // Every tick replayed and no command diverged. The recorder's drive reader may finish its
  // secure handshake with the controller's writer a few ticks after tick 0 on a loaded machine
  // (the simulation waits for the sensor topics' readers, not for the recorder's drive
  // reader): those ticks have no recorded command to compare, and say so.
  std::smatch m;
  const std::string replayed = read_file(replay_log);
  ASSERT_TRUE(std::regex_search(replayed, m,
                                std::regex("replay: 100 ticks, ([0-9]+) commands compared, 0 "
                                           "divergences")))
      << replayed;
  EXPECT_GE(std::stoi(m[1].str()), 50) << replayed;
  EXPECT_EQ(controller.wait(60s), 0) << read_file(temp_path("secure_replay_ctl.log"));
}

TEST(Security, ExperimentSmokeProtocolPassesSecure) {
  const std::string dir = make_secure_dir("secure_experiment");
  const int domain = test::test_domain(11);
  const int second = test::test_domain(12);
  const std::string out = temp_path("secure_experiment_out");
  const std::string log = temp_path("secure_experiment.log");
  Child exp = start_program("bcnav-experiment",
                            {"--protocol", "smoke", "--secure", dir, "--out", out, "--jobs", "2",
                             "--domain", std::to_string(domain) + "," + std::to_string(second)},
                            log);
  const auto rc = exp.wait(900s);
  ASSERT_TRUE(rc.has_value()) << "still running after 900 s\n" << read_file(log);
  ASSERT_EQ(*rc, 0) << read_file(log);
  const nlohmann::json m = nlohmann::json::parse(read_file(out + "/experiment.json"));
  ASSERT_FALSE(m["runs"].empty());
  for (const auto& r : m["runs"]) EXPECT_EQ(r["status"], "done") << r["id"] << ": " << r["error"];
  // Every child was started secure.
  const nlohmann::json config = nlohmann::json::parse(read_file(out + "/config.json"));
  const std::string first_run = config["runs"][0].dump();
  EXPECT_NE(first_run.find(dir), std::string::npos) << first_run;
  EXPECT_EQ(read_file(log).find("DDS security off"), std::string::npos) << read_file(log);
}

TEST(Security, BadFolderIsAClearErrorNamingTheFile) {
  const std::string dir = make_secure_dir("secure_bad");
  fs::remove(dir + "/permissions_sim.p7s");
  const std::string log = temp_path("bad_sim.log");
  Child sim = start_program("bcnav-sim",
                            {"--secure", dir, "--domain", std::to_string(test::test_domain(13)),
                             "--clock", "realtime", "--duration", "1"},
                            log);
  const auto rc = sim.wait(60s);
  ASSERT_TRUE(rc.has_value());
  EXPECT_EQ(*rc, 1) << read_file(log);
  EXPECT_NE(read_file(log).find("permissions_sim.p7s is missing"), std::string::npos)
      << read_file(log);
  // Not a folder at all: bcnav-topic names the first file it looks for.
  const std::string tlog = temp_path("bad_topic.log");
  Child topic = start_program("bcnav-topic", {"list", "--secure", temp_path("no_such_dir")}, tlog);
  const auto trc = topic.wait(60s);
  ASSERT_TRUE(trc.has_value());
  EXPECT_NE(*trc, 0);
  EXPECT_NE(read_file(tlog).find("ca_cert.pem is missing"), std::string::npos) << read_file(tlog);
}

// The cost of security, side by side in this one run: a lockstep bcnav-sim against this
// test's own controller-side endpoints answering every tick at once (so the figure is the
// wire's, not the CNN's), and the latency of camera frames from a real-time bcnav-sim (its
// stamps are CLOCK_MONOTONIC, the same clock as this process's).
struct Cost {
  double ticks_per_s = 0;
  double latency_median_ms = 0;
  double latency_p90_ms = 0;
  int frames = 0;
};

double lockstep_ticks_per_s(const std::string& secure_dir, const std::string& tag) {
  const int domain = test::test_domain(20 + static_cast<int>(tag.size()));
  const std::string stats = temp_path(tag + "_lockstep.json");
  std::vector<std::string> args{"--clock",    "lockstep", "--domain",    std::to_string(domain),
                                "--duration", "10",       "--peer-wait", "60",
                                "--quiet",    "--stats",  stats};
  if (!secure_dir.empty()) args.insert(args.end(), {"--secure", secure_dir});
  std::mutex mutex;
  // The rate from the first tick received to the last, so that discovery and the handshake
  // before tick 0 are not in it.
  std::optional<std::pair<std::uint64_t, std::int64_t>> first, newest;
  std::unique_ptr<wire::ControllerEndpoints> peer;
  std::atomic<bool> ready{false};
  peer = std::make_unique<wire::ControllerEndpoints>(
      wire::ControllerEndpoints::Options{.participant = {.domain = domain,
                                                         .name = "security-bench",
                                                         .secure_dir = secure_dir,
                                                         .identity = "controller"},
                                         .camera = true,
                                         .telemetry = false},
      wire::ControllerEndpoints::Handlers{.on_scan = [](const msg::LaserScan&) {},
                                          .on_camera = [](const msg::CameraFrame&) {},
                                          .on_pose = [](const msg::Pose2D&) {},
                                          .on_contact = [](const msg::Contact&) {},
                                          .on_tick =
                                              [&](const msg::SimTick& t) {
                                                if (!ready.load()) return;
                                                std::lock_guard lock(mutex);
                                                if (!first)
                                                  first.emplace(t.tick(), hal::monotonic_ns());
                                                newest.emplace(t.tick(), hal::monotonic_ns());
                                                // Every tick is answered, a resent one again: an
                                                // answer written before the two sides had matched
                                                // is lost (docs/topics.md).
                                                peer->drive.publish([&](msg::DriveCommand& c) {
                                                  c.header().stamp_ns(t.header().stamp_ns());
                                                  c.answers_tick(t.tick());
                                                  c.linear_mps(0.3);
                                                  c.angular_rps(0.2);
                                                  c.session(0xbe7c);
                                                  c.flags(0);
                                                });
                                              }});
  ready.store(true);
  Child sim = start_program("bcnav-sim", args, temp_path(tag + "_lockstep_sim.log"));
  const auto rc = sim.wait(300s);
  peer.reset();
  if (rc != 0) {
    ADD_FAILURE() << read_file(temp_path(tag + "_lockstep_sim.log"));
    return 0;
  }
  const nlohmann::json j = nlohmann::json::parse(read_file(stats));
  EXPECT_EQ(j["ticks"].get<int>(), 200);
  if (!first || !newest || newest->second <= first->second) return 0;
  return static_cast<double>(newest->first - first->first) /
         (static_cast<double>(newest->second - first->second) * 1e-9);
}

void camera_latency(const std::string& secure_dir, const std::string& tag, Cost& cost) {
  const int domain = test::test_domain(40 + static_cast<int>(tag.size()));
  std::vector<std::string> args{"--clock",    "realtime", "--domain",      std::to_string(domain),
                                "--duration", "8",        "--print-every", "0"};
  if (!secure_dir.empty()) args.insert(args.end(), {"--secure", secure_dir});
  std::mutex mutex;
  std::vector<double> ms;
  {
    wire::Participant p({.domain = domain,
                         .name = "security-latency",
                         .secure_dir = secure_dir,
                         .identity = "inspector"});
    wire::Reader<msg::CameraFramePubSubType> camera(
        p, wire::TopicId::kCamera, [&](const msg::CameraFrame& f, const wire::dds::SampleInfo&) {
          const double d = static_cast<double>(hal::monotonic_ns() - f.header().stamp_ns()) * 1e-6;
          std::lock_guard lock(mutex);
          ms.push_back(d);
        });
    Child sim = start_program("bcnav-sim", args, temp_path(tag + "_latency_sim.log"));
    EXPECT_EQ(sim.wait(60s), 0) << read_file(temp_path(tag + "_latency_sim.log"));
  }
  std::lock_guard lock(mutex);
  // The first frames include discovery and the handshake's last steps: skip a second's worth.
  if (ms.size() > 10) ms.erase(ms.begin(), ms.begin() + 10);
  cost.frames = static_cast<int>(ms.size());
  if (ms.empty()) return;
  std::sort(ms.begin(), ms.end());
  cost.latency_median_ms = ms[ms.size() / 2];
  cost.latency_p90_ms = ms[std::min(ms.size() - 1, ms.size() * 9 / 10)];
}

TEST(Security, CostOnTickRateAndCameraLatency) {
  const std::string dir = make_secure_dir("secure_cost");
  Cost off, on;
  // Three rounds, off and on interleaved, so that a change in the machine's load hits both
  // alike; the median of each.
  std::vector<double> off_rates, on_rates;
  for (int round = 0; round < 3; ++round) {
    off_rates.push_back(lockstep_ticks_per_s("", "off" + std::to_string(round)));
    on_rates.push_back(lockstep_ticks_per_s(dir, "on" + std::to_string(round)));
    std::printf("[security] lockstep round %d: %.0f ticks/s off, %.0f ticks/s on\n", round,
                off_rates.back(), on_rates.back());
  }
  std::sort(off_rates.begin(), off_rates.end());
  std::sort(on_rates.begin(), on_rates.end());
  off.ticks_per_s = off_rates[1];
  on.ticks_per_s = on_rates[1];
  camera_latency("", "off", off);
  camera_latency(dir, "on", on);
  ASSERT_GT(off.ticks_per_s, 0);
  ASSERT_GT(on.ticks_per_s, 0);
  ASSERT_GT(off.frames, 20);
  ASSERT_GT(on.frames, 20);
  std::printf(
      "[security] lockstep (median of 3): %.0f ticks/s off, %.0f ticks/s on (on/off %.2f); 10 "
      "simulated s each, camera 256x256 at 10 Hz, every tick answered at once\n",
      off.ticks_per_s, on.ticks_per_s, on.ticks_per_s / off.ticks_per_s);
  std::printf(
      "[security] camera frame latency (stamp to delivery, real time): median %.2f ms off, %.2f "
      "ms on (on/off %.2f); p90 %.2f ms off, %.2f ms on; %d / %d frames\n",
      off.latency_median_ms, on.latency_median_ms,
      off.latency_median_ms > 0 ? on.latency_median_ms / off.latency_median_ms : 0.0,
      off.latency_p90_ms, on.latency_p90_ms, off.frames, on.frames);
}

}  // namespace
}  // namespace bcnav
