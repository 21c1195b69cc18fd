// What the stack promises when a peer dies (issue 15, reliability), proven with real SIGKILLs of
// real processes on a DDS domain of the test's own, watched on the wire by a participant of the
// test (drive commands, controller status, pose, scan):
//  - real time, simulation killed: the controller's drive commands are stops within 3 ticks of
//    the last scan, its status says the link is lost, and a new bcnav-sim makes it drive on
//    without a restart (same DriveCommand session);
//  - real time, controller killed: the simulation holds the robot after its command timeout,
//    says so, and the pose stops changing;
//  - lockstep, simulation killed and a new one started: the controller follows it and counts
//    the restart;
//  - each kill 20 times: the survivor still runs and answers, nothing hangs, and what the
//    killed processes leave in /dev/shm is counted (Fast DDS's shared-memory transport and
//    data-sharing files), compared with what was there before, and removed.
// Every figure is printed with the prefix "[peer-faults]".
#include <dirent.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <regex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "bcnav_msgs/ControllerStatusPubSubTypes.h"
#include "bcnav_msgs/DriveCommandPubSubTypes.h"
#include "bcnav_msgs/LaserScanPubSubTypes.h"
#include "bcnav_msgs/Pose2DPubSubTypes.h"
#include "bcnav_msgs/SimTickPubSubTypes.h"
#include "hal/common/monotonic.hpp"
#include "idl/wire/participant.hpp"
#include "tests/support/programs.hpp"

namespace bcnav {
namespace {

using namespace std::chrono_literals;
using hal::monotonic_ns;
using test::json_int;
using test::read_file;
using test::start_program;
using test::temp_path;
using tools::Child;

constexpr std::int64_t kSecond = 1'000'000'000;
constexpr int kLoopKills = 20;
// The simulation's default --command-timeout: without a fresher command it stops the robot.
constexpr double kCommandTimeoutS = 0.5;

double seconds(std::int64_t ns) {
  return static_cast<double>(ns) * 1e-9;
}

// ---- the wire, as the test sees it ---------------------------------------------------------

struct DriveRow {
  std::int64_t stamp_ns;     // the controller's clock: CLOCK_MONOTONIC in real time
  std::int64_t received_ns;  // the test's CLOCK_MONOTONIC
  std::uint64_t answers_tick;
  double linear, angular;
  bool stop;
  std::uint32_t session;
};
struct StatusRow {
  std::int64_t stamp_ns, received_ns;
  bool failsafe;
  std::string reason;
};
struct TickRow {
  std::uint32_t session;
  std::uint64_t tick;
  std::int64_t received_ns;
};
struct PoseRow {
  std::int64_t stamp_ns, received_ns;
  double x, y, forward, yaw_rate;
};

// A participant of the test's own on the domain: drive commands, the controller's status and the
// simulation's clock (a lockstep tick N+1 is published only once tick N was answered); with
// `sensors`, the simulation's scan and pose too (not in lockstep, where the simulation
// counts the readers of its sensor topics before it starts).
class WireWatch {
 public:
  WireWatch(int domain, bool sensors)
      : participant_(options(domain)),
        drive_(participant_, wire::TopicId::kDrive,
               [this](const msg::DriveCommand& d, const wire::dds::SampleInfo&) {
                 std::lock_guard lock(mutex_);
                 drives_.push_back({d.header().stamp_ns(), monotonic_ns(), d.answers_tick(),
                                    d.linear_mps(), d.angular_rps(),
                                    (d.flags() & msg::DRIVE_FLAG_STOP) != 0, d.session()});
               }),
        status_(participant_, wire::TopicId::kStatus,
                [this](const msg::ControllerStatus& s, const wire::dds::SampleInfo&) {
                  std::lock_guard lock(mutex_);
                  statuses_.push_back({s.header().stamp_ns(), monotonic_ns(), s.failsafe_active(),
                                       std::string(s.failsafe_reason())});
                }),
        clock_(participant_, wire::TopicId::kClock,
               [this](const msg::SimTick& t, const wire::dds::SampleInfo&) {
                 std::lock_guard lock(mutex_);
                 ticks_.push_back({t.session(), t.tick(), monotonic_ns()});
               }) {
    if (!sensors) return;
    scan_ = std::make_unique<wire::Reader<msg::LaserScanPubSubType>>(
        participant_, wire::TopicId::kScan,
        [this](const msg::LaserScan& s, const wire::dds::SampleInfo&) {
          std::lock_guard lock(mutex_);
          scan_stamps_.push_back(s.header().stamp_ns());
        });
    pose_ = std::make_unique<wire::Reader<msg::Pose2DPubSubType>>(
        participant_, wire::TopicId::kPose,
        [this](const msg::Pose2D& p, const wire::dds::SampleInfo&) {
          std::lock_guard lock(mutex_);
          poses_.push_back({p.header().stamp_ns(), monotonic_ns(), p.x_m(), p.y_m(),
                            p.forward_mps(), p.yaw_rate_rps()});
        });
  }
  ~WireWatch() {
    pose_.reset();
    scan_.reset();
  }
  static wire::ParticipantOptions options(int domain) {
    wire::ParticipantOptions o;
    o.domain = domain;
    o.name = "peer-faults-watch";
    return o;
  }

  std::vector<DriveRow> drives() const {
    std::lock_guard lock(mutex_);
    return drives_;
  }
  std::vector<StatusRow> statuses() const {
    std::lock_guard lock(mutex_);
    return statuses_;
  }
  std::vector<TickRow> ticks() const {
    std::lock_guard lock(mutex_);
    return ticks_;
  }
  std::vector<PoseRow> poses() const {
    std::lock_guard lock(mutex_);
    return poses_;
  }
  std::vector<std::int64_t> scan_stamps() const {
    std::lock_guard lock(mutex_);
    return scan_stamps_;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<DriveRow> drives_;
  std::vector<StatusRow> statuses_;
  std::vector<PoseRow> poses_;
  std::vector<TickRow> ticks_;
  std::vector<std::int64_t> scan_stamps_;
  // Last: their listeners use the above; readers go before the participant.
  wire::Participant participant_;
  wire::Reader<msg::DriveCommandPubSubType> drive_;
  wire::Reader<msg::ControllerStatusPubSubType> status_;
  wire::Reader<msg::SimTickPubSubType> clock_;
  std::unique_ptr<wire::Reader<msg::LaserScanPubSubType>> scan_;
  std::unique_ptr<wire::Reader<msg::Pose2DPubSubType>> pose_;
};

// Polls `ready` every 10 ms until it holds or `timeout` passes.
bool eventually(const std::function<bool()>& ready, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!ready()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

// Real time: the first drive command stamped after `since_ns` that moves the robot (stamps, not
// arrival: under load a command of before may reach the test late).
std::optional<DriveRow> first_moving(const WireWatch& w, std::int64_t since_ns) {
  for (const DriveRow& d : w.drives()) {
    if (d.stamp_ns > since_ns && !d.stop && (d.linear != 0.0 || d.angular != 0.0)) return d;
  }
  return std::nullopt;
}

// The test hears the running simulation: its newest scan is from after `since_ns` and at most
// two periods old (so the last scan before a kill is the simulation's last one).
bool scans_flowing(const WireWatch& w, std::int64_t since_ns) {
  const std::vector<std::int64_t> scans = w.scan_stamps();
  if (scans.empty()) return false;
  const std::int64_t newest = *std::max_element(scans.begin(), scans.end());
  return newest > since_ns && newest > monotonic_ns() - kSecond / 10;
}

bool pose_moving_after(const WireWatch& w, std::int64_t since_ns) {
  for (const PoseRow& p : w.poses()) {
    if (p.stamp_ns > since_ns && std::abs(p.forward) > 0.05) return true;
  }
  return false;
}

// After a SIGKILL of the simulation at kill_ns: the controller's commands stamped after both the
// kill and the last scan the test saw, in order, and the 1-based position of the first stop
// among them (0: none). A tick between the last scan and the kill drove on fresh data: it is
// not one of the ticks the promise counts.
struct StopAfterKill {
  int ticks_to_stop = 0;
  int moving_after_stop = 0;  // commands that still move the robot after the first stop
  std::int64_t last_scan_ns = 0;
  std::int64_t first_stop_ns = 0;
};
StopAfterKill stop_after_kill(const WireWatch& w, std::int64_t kill_ns, std::int64_t until_ns) {
  StopAfterKill r;
  for (std::int64_t s : w.scan_stamps()) r.last_scan_ns = std::max(r.last_scan_ns, s);
  const std::int64_t from_ns = std::max(r.last_scan_ns, kill_ns);
  std::vector<DriveRow> after;
  for (const DriveRow& d : w.drives()) {
    if (d.stamp_ns > from_ns && d.stamp_ns < until_ns) after.push_back(d);
  }
  std::sort(after.begin(), after.end(),
            [](const DriveRow& a, const DriveRow& b) { return a.stamp_ns < b.stamp_ns; });
  for (std::size_t i = 0; i < after.size(); ++i) {
    const bool zero = after[i].stop && after[i].linear == 0.0 && after[i].angular == 0.0;
    if (r.ticks_to_stop == 0 && zero) {
      r.ticks_to_stop = static_cast<int>(i) + 1;
      r.first_stop_ns = after[i].stamp_ns;
    } else if (r.ticks_to_stop != 0 && !zero) {
      ++r.moving_after_stop;
    }
  }
  return r;
}

// For a failure message: the scans and commands around a kill, in ms from the kill.
std::string describe(const WireWatch& w, const StopAfterKill& s, std::int64_t kill_ns) {
  std::string out =
      "\nlast scan " + std::to_string(seconds(s.last_scan_ns - kill_ns) * 1e3) + " ms; scans:";
  for (std::int64_t t : w.scan_stamps()) {
    if (t > kill_ns - kSecond / 2) out += " " + std::to_string((t - kill_ns) / 1'000'000);
  }
  out += "\ncommands (stamp ms, received ms, stop, linear):";
  for (const DriveRow& d : w.drives()) {
    if (d.stamp_ns > kill_ns - kSecond / 2) {
      out += "\n  " + std::to_string((d.stamp_ns - kill_ns) / 1'000'000) + " " +
             std::to_string((d.received_ns - kill_ns) / 1'000'000) + " " +
             (d.stop ? "stop" : "move") + " " + std::to_string(d.linear);
    }
  }
  return out;
}

// For a failure message: the poses after a kill (ms from the kill, forward m/s, yaw rate rad/s).
std::string describe_poses(const WireWatch& w, std::int64_t kill_ns) {
  std::string out = "\nposes after the kill:";
  for (const PoseRow& p : w.poses()) {
    if (p.stamp_ns > kill_ns) {
      out += "\n  " + std::to_string((p.stamp_ns - kill_ns) / 1'000'000) + " " +
             std::to_string(p.forward) + " " + std::to_string(p.yaw_rate);
    }
  }
  return out;
}

// ---- the Fast DDS files in /dev/shm ----------------------------------------------------------

// The shared-memory transport's segments (fastrtps_<16 hex>) and ports (fastrtps_port<N>), their
// lock files (_el, _sl) and port mutexes (sem.fastrtps_port<N>_mutex), and data-sharing segments
// (fast_datasharing_<writer or reader GUID>).
bool fast_dds_file(const std::string& name) {
  return name.rfind("fastrtps_", 0) == 0 || name.rfind("sem.fastrtps_", 0) == 0 ||
         name.rfind("fast_datasharing_", 0) == 0;
}

std::set<std::string> shm_entries() {
  std::set<std::string> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/dev/shm", ec)) {
    const std::string name = e.path().filename().string();
    if (fast_dds_file(name)) out.insert(name);
  }
  return out;
}

// The Fast DDS files of /dev/shm a live process has mapped or open: what it created and what of
// its peers' it uses (/proc/PID/maps and /proc/PID/fd). The domain is the test's own, so these
// are this test's files, whatever other tests on the machine do meanwhile.
void note_shm_of(pid_t pid, std::set<std::string>& touched) {
  const std::string prefix = "/dev/shm/";
  auto take = [&](std::string path) {
    if (path.rfind(prefix, 0) != 0) return;
    path = path.substr(prefix.size());
    if (const auto sp = path.find(' '); sp != std::string::npos) path = path.substr(0, sp);
    if (fast_dds_file(path)) touched.insert(path);
  };
  std::ifstream maps("/proc/" + std::to_string(pid) + "/maps");
  std::string line;
  while (std::getline(maps, line)) {
    if (const auto at = line.find(prefix); at != std::string::npos) take(line.substr(at));
  }
  const std::string fd_dir = "/proc/" + std::to_string(pid) + "/fd";
  if (DIR* d = opendir(fd_dir.c_str())) {
    while (const dirent* e = readdir(d)) {
      char target[512];
      const std::string link = fd_dir + "/" + e->d_name;
      const ssize_t n = readlink(link.c_str(), target, sizeof target - 1);
      if (n > 0) take(std::string(target, static_cast<std::size_t>(n)));
    }
    closedir(d);
  }
}

enum class ShmKind { kTransportSegment, kPort, kDataSharing };
ShmKind shm_kind(const std::string& name) {
  if (name.rfind("fast_datasharing_", 0) == 0) return ShmKind::kDataSharing;
  if (name.find("fastrtps_port") != std::string::npos) return ShmKind::kPort;
  return ShmKind::kTransportSegment;
}

// Whether `fastdds shm clean` (fastdds-tools, /usr/share/fastdds/shm/clean.py) would remove the
// file once its owner is dead: it looks only for transport segments and ports that have an
// "_el"/"_sl" lock file nobody holds, and deletes the lock, the file and a port's mutex.
bool shm_clean_would_remove(const std::string& name, const std::set<std::string>& present) {
  static const std::regex segment("^fastrtps_[0-9a-z]{16}(_el)?$");
  static const std::regex port("^(sem\\.)?fastrtps_port([0-9]{1,5})(_el|_sl|_mutex)?$");
  std::smatch m;
  if (std::regex_match(name, segment)) {
    const std::string base = name.substr(0, 25);  // "fastrtps_" + 16
    return present.count(base + "_el") != 0;
  }
  if (std::regex_match(name, m, port)) {
    const std::string base = "fastrtps_port" + m[2].str();
    return present.count(base + "_el") != 0 || present.count(base + "_sl") != 0;
  }
  return false;
}

// What the test's processes touched, against what /dev/shm held before the test started.
class ShmLedger {
 public:
  ShmLedger() : before_(shm_entries()) {}

  void note(const Child& c) {
    if (!c.exited()) note_shm_of(c.pid(), touched_);
  }
  void note_self() { note_shm_of(getpid(), touched_); }

  // Once every process of the test is gone: the files they touched that are still there and
  // were not there before. Prints them by kind; removes them when `remove` (the test cleans up
  // after itself; nothing else may use them: the domain is this test's).
  struct Left {
    int transport = 0, ports = 0, datasharing = 0, shm_clean_removes = 0;
    int total() const { return transport + ports + datasharing; }
  };
  Left leftover(const std::string& what, int kills, bool remove) {
    const std::set<std::string> now = shm_entries();
    std::vector<std::string> left;
    for (const std::string& n : touched_) {
      if (now.count(n) != 0 && before_.count(n) == 0) left.push_back(n);
    }
    Left l;
    for (const std::string& n : left) {
      switch (shm_kind(n)) {
        case ShmKind::kTransportSegment:
          ++l.transport;
          break;
        case ShmKind::kPort:
          ++l.ports;
          break;
        case ShmKind::kDataSharing:
          ++l.datasharing;
          break;
      }
      if (shm_clean_would_remove(n, now)) ++l.shm_clean_removes;
    }
    int all_new = 0;
    for (const std::string& n : now) all_new += before_.count(n) == 0 ? 1 : 0;
    std::printf(
        "[peer-faults] %s, %d SIGKILLs: /dev/shm Fast DDS entries before %zu, after %zu (%d new, "
        "any test's); touched by this test's processes %zu, still there %zu: transport segment "
        "files %d, port files %d, data-sharing segments %d; `fastdds shm clean` would remove %d "
        "of them\n",
        what.c_str(), kills, before_.size(), now.size(), all_new, touched_.size(), left.size(),
        l.transport, l.ports, l.datasharing, l.shm_clean_removes);
    for (const std::string& n : left) std::printf("[peer-faults]   left: %s\n", n.c_str());
    if (remove) {
      for (const std::string& n : left) std::filesystem::remove("/dev/shm/" + n);
    }
    return l;
  }

 private:
  std::set<std::string> before_;
  std::set<std::string> touched_;
};

// ---- the programs ----------------------------------------------------------------------------

std::vector<std::string> sim_args(int domain, const std::string& clock,
                                  const std::string& stats = "") {
  std::vector<std::string> a = {"--domain", std::to_string(domain), "--clock",
                                clock,      "--print-every",        "0"};
  if (!stats.empty()) a.insert(a.end(), {"--stats", stats});
  return a;
}

std::vector<std::string> controller_args(int domain, const std::string& clock,
                                         const std::string& stats) {
  std::vector<std::string> a = {
      "--domain",    std::to_string(domain), "--clock", clock,     "--mode",
      "train-laser", "--print-every",        "1",       "--stats", stats};
  if (clock == "lockstep") a.insert(a.end(), {"--lockstep-patience", "0.5"});
  return a;
}

// SIGKILL, and the kernel must reap it at once.
void kill_hard(Child& c) {
  c.signal(SIGKILL);
  const auto code = c.wait(5s);
  ASSERT_TRUE(code.has_value()) << c.name() << " not reaped 5 s after SIGKILL";
  EXPECT_EQ(*code, -SIGKILL) << c.describe_status();
}

// SIGTERM: a clean exit within 20 s (nothing stuck).
void stop_clean(Child& c) {
  c.signal(SIGTERM);
  const auto code = c.wait(20s);
  ASSERT_TRUE(code.has_value()) << c.name() << " still running 20 s after SIGTERM\n"
                                << c.log_tail(30);
  EXPECT_EQ(*code, 0) << c.name() << ": " << c.describe_status() << "\n" << c.log_tail(30);
}

// For a failure message: stops both (SIGTERM, so their buffered output reaches the logs) and
// returns the end of each log.
std::string stop_and_show(Child& a, Child& b) {
  a.signal(SIGTERM);
  b.signal(SIGTERM);
  a.wait(10s);
  b.wait(10s);
  return "\n" + a.name() + ":\n" + a.log_tail(12) + "\n" + b.name() + ":\n" + b.log_tail(12);
}

// ---- 1. real time, the simulation killed -----------------------------------------------------

TEST(PeerFaults, RealTimeSimulationKilledStopsTheRobotAndANewOneDrivesOn) {
  const int domain = test::test_domain(61);
  const std::string clog = temp_path("rt_sim_kill_controller.log");
  const std::string cstats = temp_path("rt_sim_kill_controller.json");
  WireWatch w(domain, /*sensors=*/true);
  Child controller =
      start_program("bcnav-controller", controller_args(domain, "realtime", cstats), clog);
  std::int64_t started = monotonic_ns();
  Child sim =
      start_program("bcnav-sim", sim_args(domain, "realtime"), temp_path("rt_sim_kill_sim1.log"));
  ASSERT_TRUE(eventually([&] { return first_moving(w, started).has_value(); }, 60s))
      << "the controller never drove\n"
      << read_file(clog);
  std::this_thread::sleep_for(1s);  // driving steadily
  ASSERT_TRUE(eventually([&] { return scans_flowing(w, started); }, 30s)) << "no scans heard";
  const std::uint32_t session = w.drives().back().session;

  const std::int64_t kill_ns = monotonic_ns();
  kill_hard(sim);
  // It says the peer is gone: the status (1 Hz) names the link.
  std::optional<StatusRow> lost;
  ASSERT_TRUE(eventually(
      [&] {
        for (const StatusRow& s : w.statuses()) {
          if (s.received_ns > kill_ns && s.failsafe && s.reason.rfind("link: robot lost", 0) == 0) {
            lost = s;
            return true;
          }
        }
        return false;
      },
      5s))
      << "no status says the link is lost\n"
      << read_file(clog);
  std::this_thread::sleep_for(300ms);  // a few more stops on the wire
  EXPECT_FALSE(controller.poll()) << controller.describe_status() << "\n" << read_file(clog);

  const StopAfterKill stop = stop_after_kill(w, kill_ns, monotonic_ns());
  std::printf(
      "[peer-faults] realtime sim SIGKILL: drive commands zero on controller tick %d after the "
      "kill (%.0f ms after the last scan, %.0f ms after the kill); status 'link: robot lost' %.2f "
      "s "
      "after the kill (status is 1 Hz)\n",
      stop.ticks_to_stop, seconds(stop.first_stop_ns - stop.last_scan_ns) * 1e3,
      seconds(stop.first_stop_ns - kill_ns) * 1e3, seconds(lost->stamp_ns - kill_ns));
  EXPECT_GE(stop.ticks_to_stop, 1) << "no stop command after the kill";
  EXPECT_LE(stop.ticks_to_stop, 3);
  EXPECT_EQ(stop.moving_after_stop, 0) << "the robot was driven again without a simulation";
  // Every command from the one that declared the link lost on is a stop.
  for (const DriveRow& d : w.drives()) {
    if (d.stamp_ns >= lost->stamp_ns) {
      EXPECT_TRUE(d.stop) << "command at " << d.stamp_ns;
    }
  }

  // Its console says it too (a status line per second, line-buffered into the log), before a
  // new simulation ends the episode.
  EXPECT_TRUE(eventually(
      [&] { return read_file(clog).find("FAILSAFE: link: robot lost") != std::string::npos; }, 5s))
      << read_file(clog);

  // A new simulation on the same domain: the same controller drives on.
  const std::int64_t restart_ns = monotonic_ns();
  Child sim2 =
      start_program("bcnav-sim", sim_args(domain, "realtime"), temp_path("rt_sim_kill_sim2.log"));
  ASSERT_TRUE(eventually([&] { return first_moving(w, restart_ns).has_value(); }, 60s))
      << "the controller did not drive on with the new simulation\n"
      << read_file(clog);
  const DriveRow resumed = *first_moving(w, restart_ns);
  std::printf(
      "[peer-faults] realtime sim restart: the controller drives again %.2f s after the new "
      "bcnav-sim was started (same controller, session %u)\n",
      seconds(resumed.received_ns - restart_ns), resumed.session);
  EXPECT_EQ(resumed.session, session) << "the controller restarted";
  EXPECT_TRUE(eventually(
      [&] {
        const auto st = w.statuses();
        return !st.empty() && st.back().received_ns > resumed.received_ns && !st.back().failsafe;
      },
      5s))
      << "the failsafe did not clear in the status";
  EXPECT_FALSE(controller.poll()) << read_file(clog);

  stop_clean(controller);
  stop_clean(sim2);
  const std::string stats = read_file(cstats);
  EXPECT_EQ(json_int(stats, "link: robot lost"), 1) << stats;
}

// ---- 2. real time, the controller killed -----------------------------------------------------

TEST(PeerFaults, RealTimeControllerKilledTheSimulationHoldsTheRobot) {
  const int domain = test::test_domain(62);
  const std::string slog = temp_path("rt_ctl_kill_sim.log");
  const std::string sstats = temp_path("rt_ctl_kill_sim.json");
  WireWatch w(domain, /*sensors=*/true);
  Child sim = start_program("bcnav-sim", sim_args(domain, "realtime", sstats), slog);
  const std::int64_t started = monotonic_ns();
  Child controller = start_program("bcnav-controller",
                                   controller_args(domain, "realtime", temp_path("rt_ctl.json")),
                                   temp_path("rt_ctl_kill_controller.log"));
  ASSERT_TRUE(eventually([&] { return pose_moving_after(w, started); }, 60s))
      << "the robot never moved\n"
      << read_file(controller.log_path());
  std::this_thread::sleep_for(500ms);

  const std::int64_t kill_ns = monotonic_ns();
  kill_hard(controller);
  std::this_thread::sleep_for(3s);
  EXPECT_FALSE(sim.poll()) << read_file(slog);

  // When it stopped: the first pose after the kill from which on the robot stands still.
  const std::vector<PoseRow> poses = w.poses();
  std::int64_t stopped_ns = 0;
  for (const PoseRow& p : poses) {
    if (p.stamp_ns <= kill_ns) continue;
    const bool still = std::abs(p.forward) < 0.005 && std::abs(p.yaw_rate) < 0.01;
    if (!still) stopped_ns = 0;
    if (still && stopped_ns == 0) stopped_ns = p.stamp_ns;
  }
  // And over the last second: how far it moved.
  double moved_m = 0.0;
  const PoseRow& last = poses.back();
  for (const PoseRow& p : poses) {
    if (p.stamp_ns >= last.stamp_ns - kSecond) {
      moved_m = std::max(moved_m, std::hypot(p.x - last.x, p.y - last.y));
    }
  }
  std::printf(
      "[peer-faults] realtime controller SIGKILL: the simulation held the robot %.2f s after "
      "the kill (command timeout %.2f s); it moved %.3f mm over the last second\n",
      seconds(stopped_ns - kill_ns), kCommandTimeoutS, moved_m * 1e3);
  ASSERT_GT(stopped_ns, 0) << "the robot never stood still";
  EXPECT_LT(seconds(stopped_ns - kill_ns), kCommandTimeoutS + 1.5);
  EXPECT_LT(moved_m, 1e-3);
  // Still alive and publishing.
  EXPECT_GT(last.received_ns, monotonic_ns() - kSecond / 2) << "no pose for 0.5 s";

  stop_clean(sim);
  const std::string stats = read_file(sstats);
  EXPECT_EQ(json_int(stats, "command_timeouts"), 1) << stats;
  // Its log says so (stdout to a file is flushed at exit).
  EXPECT_NE(read_file(slog).find("no drive command for 0.50 s, stopping the robot"),
            std::string::npos)
      << read_file(slog);
}

// ---- 3. lockstep, the simulation killed and restarted ----------------------------------------

// Lockstep: the highest tick of a simulation session not in `old` (-1: none), and when its tick
// `at` was heard.
long long newest_tick(const WireWatch& w, const std::set<std::uint32_t>& old) {
  long long top = -1;
  for (const TickRow& t : w.ticks()) {
    if (old.count(t.session) == 0) top = std::max(top, static_cast<long long>(t.tick));
  }
  return top;
}
std::int64_t heard_tick(const WireWatch& w, const std::set<std::uint32_t>& old, std::uint64_t at) {
  for (const TickRow& t : w.ticks()) {
    if (old.count(t.session) == 0 && t.tick == at) return t.received_ns;
  }
  return 0;
}
std::set<std::uint32_t> sessions(const WireWatch& w) {
  std::set<std::uint32_t> out;
  for (const TickRow& t : w.ticks()) out.insert(t.session);
  return out;
}

TEST(PeerFaults, LockstepSimulationKilledARestartIsFollowedAndCounted) {
  const int domain = test::test_domain(63);
  const std::string clog = temp_path("ls_kill_controller.log");
  const std::string cstats = temp_path("ls_kill_controller.json");
  WireWatch w(domain, /*sensors=*/false);
  Child controller =
      start_program("bcnav-controller", controller_args(domain, "lockstep", cstats), clog);
  Child sim = start_program("bcnav-sim", sim_args(domain, "lockstep"), temp_path("ls_sim1.log"));
  ASSERT_TRUE(eventually([&] { return newest_tick(w, {}) >= 60; }, 120s)) << read_file(clog);
  const std::uint32_t session = w.drives().back().session;

  kill_hard(sim);
  const std::set<std::uint32_t> old = sessions(w);
  const long long before_kill = newest_tick(w, {});
  std::this_thread::sleep_for(1500ms);
  EXPECT_FALSE(controller.poll()) << "the controller gave up without its simulation\n"
                                  << read_file(clog);

  const std::int64_t restart_ns = monotonic_ns();
  Child sim2 = start_program("bcnav-sim", sim_args(domain, "lockstep"), temp_path("ls_sim2.log"));
  // The new simulation (a new session) starts at tick 0 again and publishes tick N+1 only once
  // tick N is answered: the controller follows it from its start.
  ASSERT_TRUE(eventually([&] { return newest_tick(w, old) >= 20; }, 60s))
      << "the controller did not follow the new simulation" << stop_and_show(sim2, controller);
  const std::int64_t answered_ns = heard_tick(w, old, 1);  // tick 0 was answered
  bool answered_zero = false;
  for (const DriveRow& d : w.drives()) {
    if (d.received_ns > restart_ns) {
      EXPECT_EQ(d.session, session) << "the controller restarted";
      answered_zero = answered_zero || d.answers_tick == 0;
    }
  }
  EXPECT_TRUE(answered_zero) << "no answer to the new simulation's tick 0";
  std::printf(
      "[peer-faults] lockstep sim SIGKILL at tick %lld and a new bcnav-sim: the controller "
      "answered its tick 0 within %.2f s of its start (same controller)\n",
      before_kill, seconds(answered_ns - restart_ns));

  stop_clean(controller);
  stop_clean(sim2);
  const std::string stats = read_file(cstats);
  EXPECT_EQ(json_int(stats, "clock_restarts"), 1) << stats << read_file(clog);
}

// ---- 4. each kill 20 times -------------------------------------------------------------------

// What a kill loop may leave in /dev/shm once every process is gone (removed afterwards). Fast
// DDS reclaims what the shared-memory transport leaves: a dead peer's ports are taken over by
// the next participant that opens them, and the survivor removes a dead peer's segment once
// its lock is free (checked every 5 s). A handful may be left at the end, not one per kill.
// Data-sharing segments (the camera writer's) are removed only by their owner: one per kill.
void expect_shm_reclaimed(ShmLedger& shm, const std::string& what) {
  const ShmLedger::Left left = shm.leftover(what, kLoopKills, true);
  EXPECT_LE(left.transport + left.ports, 12);
  EXPECT_LE(left.datasharing, kLoopKills);
}

TEST(PeerFaultLoop, RealTimeSimulationKilledTwentyTimes) {
  const int domain = test::test_domain(64);
  ShmLedger shm;
  const std::string clog = temp_path("loop_rt_sim_controller.log");
  const std::string cstats = temp_path("loop_rt_sim_controller.json");
  int worst_ticks = 0;
  double resume_sum = 0.0, resume_max = 0.0;
  {
    WireWatch w(domain, /*sensors=*/true);
    Child controller =
        start_program("bcnav-controller", controller_args(domain, "realtime", cstats), clog);
    for (int i = 0; i <= kLoopKills; ++i) {
      const std::int64_t started = monotonic_ns();
      Child sim = start_program("bcnav-sim", sim_args(domain, "realtime"),
                                temp_path("loop_rt_sim_" + std::to_string(i) + ".log"));
      ASSERT_TRUE(eventually([&] { return first_moving(w, started).has_value(); }, 60s))
          << "iteration " << i << ": the controller does not drive\n"
          << read_file(clog);
      const double resume = seconds(first_moving(w, started)->received_ns - started);
      resume_sum += resume;
      resume_max = std::max(resume_max, resume);
      ASSERT_TRUE(eventually([&] { return scans_flowing(w, started); }, 30s))
          << "iteration " << i << ": the test hears no scans";
      shm.note(sim);
      shm.note(controller);
      shm.note_self();
      ASSERT_FALSE(controller.poll()) << "iteration " << i << "\n" << read_file(clog);
      if (i == kLoopKills) {
        // The last one: the controller drove with it. The controller goes first, so that a
        // simulation's clean exit is not one more "link lost".
        stop_clean(controller);
        stop_clean(sim);
        break;
      }
      const std::int64_t kill_ns = monotonic_ns();
      kill_hard(sim);
      ASSERT_TRUE(eventually(
          [&] { return stop_after_kill(w, kill_ns, monotonic_ns()).ticks_to_stop > 0; }, 3s))
          << "iteration " << i << ": no stop after the kill"
          << describe(w, stop_after_kill(w, kill_ns, monotonic_ns()), kill_ns) << "\n"
          << controller.log_tail(20);
      std::this_thread::sleep_for(100ms);
      const StopAfterKill s = stop_after_kill(w, kill_ns, monotonic_ns());
      worst_ticks = std::max(worst_ticks, s.ticks_to_stop);
      // Past the link's silence limit (hal/dds, 0.5 s): each kill is one "link lost" episode.
      std::this_thread::sleep_for(500ms);
      EXPECT_LE(s.ticks_to_stop, 3) << "iteration " << i << describe(w, s, kill_ns);
      EXPECT_EQ(s.moving_after_stop, 0) << "iteration " << i << describe(w, s, kill_ns);
    }
  }
  std::printf(
      "[peer-faults] realtime sim SIGKILL x%d: the controller survived; worst %d ticks to stop, "
      "drives again %.2f s (mean) / %.2f s (worst) after each new bcnav-sim\n",
      kLoopKills, worst_ticks, resume_sum / (kLoopKills + 1), resume_max);
  EXPECT_EQ(json_int(read_file(cstats), "link: robot lost"), kLoopKills) << read_file(cstats);
  expect_shm_reclaimed(shm, "realtime sim kill loop");
}

TEST(PeerFaultLoop, RealTimeControllerKilledTwentyTimes) {
  const int domain = test::test_domain(65);
  ShmLedger shm;
  const std::string slog = temp_path("loop_rt_ctl_sim.log");
  const std::string sstats = temp_path("loop_rt_ctl_sim.json");
  double hold_max = 0.0;
  {
    WireWatch w(domain, /*sensors=*/true);
    Child sim = start_program("bcnav-sim", sim_args(domain, "realtime", sstats), slog);
    for (int i = 0; i <= kLoopKills; ++i) {
      const std::int64_t started = monotonic_ns();
      Child controller =
          start_program("bcnav-controller",
                        controller_args(domain, "realtime",
                                        temp_path("loop_rt_ctl_" + std::to_string(i) + ".json")),
                        temp_path("loop_rt_ctl_" + std::to_string(i) + ".log"));
      ASSERT_TRUE(eventually([&] { return pose_moving_after(w, started); }, 60s))
          << "iteration " << i << ": the robot does not move\n"
          << read_file(controller.log_path());
      shm.note(sim);
      shm.note(controller);
      shm.note_self();
      ASSERT_FALSE(sim.poll()) << "iteration " << i << "\n" << read_file(slog);
      if (i == kLoopKills) {
        stop_clean(controller);
        break;
      }
      const std::int64_t kill_ns = monotonic_ns();
      kill_hard(controller);
      std::int64_t still_ns = 0;
      ASSERT_TRUE(eventually(
          [&] {
            for (const PoseRow& p : w.poses()) {
              if (p.stamp_ns > kill_ns + static_cast<std::int64_t>(kCommandTimeoutS * 1e9) &&
                  std::abs(p.forward) < 0.005 && std::abs(p.yaw_rate) < 0.01) {
                still_ns = p.stamp_ns;
                return true;
              }
            }
            return false;
          },
          3s))
          << "iteration " << i << ": the robot was not held" << describe_poses(w, kill_ns);
      hold_max = std::max(hold_max, seconds(still_ns - kill_ns));
      // The next controller at once: it takes a participant id of its own, so the simulation
      // reaches it (idl/wire/participant_id.hpp).
    }
    std::this_thread::sleep_for(300ms);
    EXPECT_GT(w.poses().back().received_ns, monotonic_ns() - kSecond / 2)
        << "the simulation stopped publishing";
    stop_clean(sim);
  }
  const std::string stats = read_file(sstats);
  std::printf(
      "[peer-faults] realtime controller SIGKILL x%d: the simulation survived; the robot held "
      "at most %.2f s after a kill; command timeouts %lld, controller sessions seen %lld\n",
      kLoopKills, hold_max, json_int(stats, "command_timeouts"), json_int(stats, "peer_resets"));
  // One timeout per kill, and one after the last controller's clean exit.
  EXPECT_GE(json_int(stats, "command_timeouts"), kLoopKills) << stats;
  EXPECT_LT(hold_max, kCommandTimeoutS + 1.5);
  expect_shm_reclaimed(shm, "realtime controller kill loop");
}

TEST(PeerFaultLoop, LockstepSimulationKilledTwentyTimes) {
  const int domain = test::test_domain(66);
  ShmLedger shm;
  const std::string clog = temp_path("loop_ls_controller.log");
  const std::string cstats = temp_path("loop_ls_controller.json");
  double resume_max = 0.0;
  {
    WireWatch w(domain, /*sensors=*/false);
    Child controller =
        start_program("bcnav-controller", controller_args(domain, "lockstep", cstats), clog);
    std::set<std::uint32_t> old;  // the sessions of the simulations killed so far
    for (int i = 0; i <= kLoopKills; ++i) {
      const std::int64_t started = monotonic_ns();
      Child sim = start_program("bcnav-sim", sim_args(domain, "lockstep"),
                                temp_path("loop_ls_sim_" + std::to_string(i) + ".log"));
      ASSERT_TRUE(eventually([&] { return newest_tick(w, old) >= 10; }, 60s))
          << "iteration " << i << ": the controller does not answer"
          << stop_and_show(sim, controller);
      resume_max = std::max(resume_max, seconds(heard_tick(w, old, 1) - started));
      shm.note(sim);
      shm.note(controller);
      shm.note_self();
      ASSERT_FALSE(controller.poll()) << "iteration " << i << "\n" << read_file(clog);
      if (i == kLoopKills) {
        stop_clean(controller);
        stop_clean(sim);
        break;
      }
      kill_hard(sim);
      old = sessions(w);
      // The next simulation at once. Before each process took a participant id of its own
      // (idl/wire/participant_id.hpp), one started at once was, from about the twentieth
      // restart on, never answered: it took the dead one's id, and the controller kept writing
      // to the dead one's shared-memory port (docs/reliability.md).
    }
  }
  const std::string stats = read_file(cstats);
  std::printf(
      "[peer-faults] lockstep sim SIGKILL x%d: the controller survived; clock restarts %lld; a "
      "new bcnav-sim answered at most %.2f s after its start\n",
      kLoopKills, json_int(stats, "clock_restarts"), resume_max);
  EXPECT_EQ(json_int(stats, "clock_restarts"), kLoopKills) << stats;
  expect_shm_reclaimed(shm, "lockstep sim kill loop");
}

}  // namespace
}  // namespace bcnav
