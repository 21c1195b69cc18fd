// bcnav-sim and bcnav-controller on two hosts: each in a network namespace of its own, joined
// by one veth pair, so the only path between them is a network link the test can cut. Cutting
// it must stop the robot within the controller's staleness limit (its failsafe holds, its drive
// commands are zero, and the simulation, which hears nothing either, stops on its own command
// timeout); restoring it must let the robot drive on. What the other integration tests cannot
// show on one host: DDS over a real UDP path, and a link that goes away under a running robot.
//
// Shared memory is ruled out, not only unused: each program gets a /dev/shm of its own (a
// tmpfs in the mount namespace `ip netns exec` makes), so Fast DDS's shared-memory transport
// and the camera's data-sharing have nothing in common on the two sides, whatever a Fast DDS
// XML default profile (FASTRTPS_DEFAULT_PROFILES_FILE, which the programs apply) says.
//
// Needs root or CAP_NET_ADMIN + CAP_SYS_ADMIN and iproute2; skipped with the reason otherwise.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "hal/common/monotonic.hpp"
#include "tests/support/programs.hpp"

namespace bcnav {
namespace {

using namespace std::chrono_literals;
using test::read_file;
using test::temp_path;
using tools::Child;

struct Command {
  int status = -1;  // the shell's exit status
  std::string output;
};

// Runs a shell command, stdout and stderr together.
Command run(const std::string& cmd) {
  Command c;
  std::FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (p == nullptr) return c;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p) != nullptr) c.output += buf;
  const int rc = pclose(p);
  c.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  return c;
}

// The two hosts: namespaces "bcnav<pid>a" and "...b" (unique to this test process), a veth pair
// between them with 10.77.N.1/24 and .2/24. Removed when the guard goes out of scope, however
// the test ends: deleting a namespace deletes the veth end inside it, and nothing is created in
// the test's own namespace. Declare it before the children, so that they are killed first.
class TwoHosts {
 public:
  TwoHosts() {
    const std::string id = std::to_string(getpid());
    ns_[0] = "bcnav" + id + "a";
    ns_[1] = "bcnav" + id + "b";
    veth_[0] = "bv" + id + "a";  // interface names: at most 15 characters
    veth_[1] = "bv" + id + "b";
    subnet_ = "10.77." + std::to_string(getpid() % 250 + 1) + ".";
  }
  ~TwoHosts() {
    for (int i = 1; i >= 0; --i) {
      if (created_[i]) run(ip_ + " netns del " + ns_[i]);
    }
  }
  TwoHosts(const TwoHosts&) = delete;
  TwoHosts& operator=(const TwoHosts&) = delete;

  // Creates both hosts and the link; "" on success, else why it cannot be done here.
  std::string setup() {
    const Command which = run("command -v ip");
    if (which.status != 0 || which.output.empty()) {
      return "the ip command (iproute2) is not installed; tools/setup.sh installs it";
    }
    ip_ = which.output.substr(0, which.output.find('\n'));
    for (int i = 0; i < 2; ++i) {
      const Command c = run(ip_ + " netns add " + ns_[i]);
      if (c.status != 0) {
        return "cannot create a network namespace (needs root or CAP_NET_ADMIN): " + c.output;
      }
      created_[i] = true;
    }
    const std::vector<std::string> steps = {
        "link add " + veth_[0] + " netns " + ns_[0] + " type veth peer name " + veth_[1] +
            " netns " + ns_[1],
        "-n " + ns_[0] + " addr add " + subnet_ + "1/24 dev " + veth_[0],
        "-n " + ns_[1] + " addr add " + subnet_ + "2/24 dev " + veth_[1],
        "-n " + ns_[0] + " link set lo up",
        "-n " + ns_[1] + " link set lo up",
        "-n " + ns_[0] + " link set " + veth_[0] + " up",
        "-n " + ns_[1] + " link set " + veth_[1] + " up",
    };
    for (const std::string& s : steps) {
      const Command c = run(ip_ + " " + s);
      if (c.status != 0) return "ip " + s + ": " + c.output;
    }
    // A private /dev/shm must be possible, or shared memory could not be ruled out.
    const Command shm = run(ip_ + " netns exec " + ns_[0] + " sh -c '" + kPrivateShm + "'");
    if (shm.status != 0) return "cannot mount a private /dev/shm in a namespace: " + shm.output;
    return "";
  }

  // Starts a program of the build on host 0 or 1, with a /dev/shm of its own.
  Child start(int host, const std::string& program, const std::vector<std::string>& args,
              const std::string& log) const {
    std::vector<std::string> argv = {"netns",
                                     "exec",
                                     ns_[host],
                                     "/bin/sh",
                                     "-c",
                                     std::string(kPrivateShm) + " && exec \"$0\" \"$@\"",
                                     test::bin_dir() + "/" + program};
    argv.insert(argv.end(), args.begin(), args.end());
    return Child(program, ip_, argv, test::temp_dir(), log);
  }

  // Host 0's end of the link down or up: "" on success, else ip's message.
  std::string link(bool up) const {
    const Command c = run(ip_ + " -n " + ns_[0] + " link set " + veth_[0] + (up ? " up" : " down"));
    return c.status == 0 ? "" : c.output;
  }

 private:
  static constexpr const char* kPrivateShm = "mount -t tmpfs -o size=256m bcnav-shm /dev/shm";
  std::string ip_ = "ip";
  std::string ns_[2];
  std::string veth_[2];
  std::string subnet_;
  bool created_[2] = {false, false};
};

// One row of the controller's event log (kind,stamp_ns,tick,v0,v1,v2,v3,"text").
struct Row {
  std::string kind;
  std::int64_t stamp_ns = 0;
  long long tick = 0;
  double v[4] = {};
  std::string text;
};

// The complete rows written so far (a line still being written is left for the next read).
std::vector<Row> read_events(const std::string& path) {
  std::vector<Row> rows;
  const std::string all = read_file(path);
  std::size_t at = all.find('\n');  // after the header
  while (at != std::string::npos) {
    const std::size_t end = all.find('\n', at + 1);
    if (end == std::string::npos) break;
    const std::string line = all.substr(at + 1, end - at - 1);
    at = end;
    std::stringstream ss(line);
    Row r;
    std::string f[7];
    bool ok = true;
    for (std::string& field : f) ok = ok && static_cast<bool>(std::getline(ss, field, ','));
    if (!ok) continue;
    std::getline(ss, r.text);
    try {
      r.kind = f[0];
      r.stamp_ns = std::stoll(f[1]);
      r.tick = std::stoll(f[2]);
      for (int i = 0; i < 4; ++i) r.v[i] = std::stod(f[3 + i]);
    } catch (const std::exception&) {
      continue;
    }
    rows.push_back(r);
  }
  return rows;
}

// Polls the event log until `pick` chooses a row; that row, or nullopt after `timeout`.
std::optional<Row> wait_for_row(const std::string& path,
                                const std::function<bool(const Row&)>& pick,
                                std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    for (const Row& r : read_events(path)) {
      if (pick(r)) return r;
    }
    if (std::chrono::steady_clock::now() > deadline) return std::nullopt;
    std::this_thread::sleep_for(20ms);
  }
}

bool failsafe_on(const Row& r) {
  return r.kind == "failsafe" && r.v[0] != 0.0;
}
bool failsafe_off(const Row& r) {
  return r.kind == "failsafe" && r.v[0] == 0.0;
}
double ms_between(std::int64_t from_ns, std::int64_t to_ns) {
  return static_cast<double>(to_ns - from_ns) * 1e-6;
}

// One status line of bcnav-sim (--print-every): simulated time, drive commands received so
// far, the robot's forward and turn rate.
struct SimLine {
  double t = 0.0;
  long long drives = 0;
  double v = 0.0;
  double w = 0.0;
};

std::vector<SimLine> sim_lines(const std::string& text) {
  static const std::regex re(R"(t=\s*([0-9.]+)s .* drive ([0-9]+) .* v=(-?[0-9.]+) w=(-?[0-9.]+))");
  std::vector<SimLine> out;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line)) {
    std::smatch m;
    if (!std::regex_search(line, m, re)) continue;
    out.push_back({std::stod(m[1].str()), std::stoll(m[2].str()), std::stod(m[3].str()),
                   std::stod(m[4].str())});
  }
  return out;
}

bool at_rest(const SimLine& l) {
  return std::abs(l.v) < 0.01 && std::abs(l.w) < 0.01;
}

// Waits until the controller has driven with every input fresh for `quiet` (its failsafe
// cleared and not set since): the moment to cut the link is one where nothing else holds the
// robot. False after `timeout`.
bool wait_until_driving(const std::string& events, std::chrono::milliseconds quiet,
                        std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    const std::vector<Row> rows = read_events(events);
    const Row* last = nullptr;
    for (const Row& r : rows) {
      if (r.kind == "failsafe") last = &r;
    }
    if (last != nullptr && failsafe_off(*last) &&
        hal::monotonic_ns() - last->stamp_ns >=
            std::chrono::duration_cast<std::chrono::nanoseconds>(quiet).count()) {
      return true;
    }
    std::this_thread::sleep_for(50ms);
  }
  return false;
}

TEST(TwoHosts, ACutLinkStopsTheRobotAndItDrivesOnWhenTheLinkReturns) {
  TwoHosts net;
  if (const std::string why = net.setup(); !why.empty()) GTEST_SKIP() << why;
  const std::string d = std::to_string(test::test_domain());
  const std::string events = temp_path("two_hosts_events.csv");
  const std::string cstats = temp_path("two_hosts_controller.json");
  const std::string sstats = temp_path("two_hosts_sim.json");
  const std::string clog = temp_path("two_hosts_controller.log");
  const std::string slog = temp_path("two_hosts_sim.log");
  Child sim = net.start(
      0, "bcnav-sim",
      {"--clock", "realtime", "--domain", d, "--print-every", "0.1", "--stats", sstats}, slog);
  Child controller = net.start(1, "bcnav-controller",
                               {"--clock", "realtime", "--domain", d, "--duration", "300",
                                "--print-every", "1", "--log", events, "--stats", cstats},
                               clog);

  // Discovery over the link (multicast on the veth), then steady driving.
  ASSERT_TRUE(wait_until_driving(events, 1500ms, 90s))
      << "the controller never drove with every input fresh\n"
      << controller.log_tail(20) << sim.log_tail(10);

  // Cut: the controller must hold the robot within its staleness limit.
  // The simulation's status lines (flushed every 0.1 s) from here on are the cut's.
  const std::size_t sim_at_cut = read_file(slog).size();
  const std::int64_t cut_ns = hal::monotonic_ns();
  ASSERT_EQ(net.link(false), "");
  const std::optional<Row> stop = wait_for_row(
      events, [&](const Row& r) { return failsafe_on(r) && r.stamp_ns >= cut_ns; }, 10s);
  ASSERT_TRUE(stop.has_value()) << "no failsafe after the link was cut\n"
                                << controller.log_tail(20);
  // Held longer than the simulation's command timeout (0.5 s), so it stops the robot too.
  std::this_thread::sleep_for(3s);

  // Restore: the robot must drive on.
  const std::size_t sim_at_restore = read_file(slog).size();
  const std::int64_t restore_ns = hal::monotonic_ns();
  ASSERT_EQ(net.link(true), "");
  const std::optional<Row> resume = wait_for_row(
      events, [&](const Row& r) { return failsafe_off(r) && r.stamp_ns >= restore_ns; }, 60s);
  ASSERT_TRUE(resume.has_value()) << "the failsafe never cleared after the link came back\n"
                                  << controller.log_tail(20);
  std::this_thread::sleep_for(2s);

  controller.signal(SIGINT);
  ASSERT_EQ(controller.wait(30s), 0) << controller.log_tail(20);
  sim.signal(SIGINT);
  ASSERT_EQ(sim.wait(30s), 0) << sim.log_tail(20);

  const std::vector<Row> rows = read_events(events);
  // The controller's tick when the link went down, and what it commanded after.
  long long cut_tick = -1;
  for (const Row& r : rows) {
    if (r.kind == "drive" && r.stamp_ns <= cut_ns) cut_tick = r.tick;
  }
  ASSERT_GE(cut_tick, 0);
  long long held = 0;
  long long moving_while_held = 0;
  long long driving_after = 0;
  std::optional<Row> first_drive_after;
  for (const Row& r : rows) {
    if (r.kind != "drive") continue;
    if (r.tick >= stop->tick && r.tick < resume->tick) {
      ++held;
      // v0 linear, v1 angular, v2 stop, v3 source (0: failsafe)
      if (r.v[0] != 0.0 || r.v[1] != 0.0 || r.v[2] == 0.0 || r.v[3] != 0.0) ++moving_while_held;
    }
    if (r.tick >= resume->tick && r.v[2] == 0.0 && r.v[3] != 0.0) {
      ++driving_after;
      if (!first_drive_after) first_drive_after = r;
    }
  }
  // The simulation's side: what it printed while the link was down, and after.
  const std::string sim_out = read_file(slog);
  const std::string during = sim_out.substr(0, sim_at_restore).substr(sim_at_cut);
  const std::string after = sim_out.substr(sim_at_restore);
  const std::vector<SimLine> before_lines = sim_lines(sim_out.substr(0, sim_at_cut));
  const std::vector<SimLine> cut_lines = sim_lines(during);
  const std::vector<SimLine> after_lines = sim_lines(after);
  ASSERT_FALSE(before_lines.empty()) << sim_out;
  ASSERT_FALSE(cut_lines.empty()) << sim_out;
  ASSERT_FALSE(after_lines.empty()) << sim_out;
  const bool sim_timed_out = during.find("no drive command for") != std::string::npos;
  const auto rest = std::find_if(cut_lines.begin(), cut_lines.end(), at_rest);
  const double sim_cut_t = before_lines.back().t;
  const long long drives_at_restore = cut_lines.back().drives;
  long long moving_after = 0;
  for (const SimLine& l : after_lines) {
    if (l.drives > drives_at_restore && !at_rest(l)) ++moving_after;
  }

  std::printf("[two-hosts] link cut: failsafe %.0f ms after the cut, %lld ticks (%s)\n",
              ms_between(cut_ns, stop->stamp_ns), stop->tick - cut_tick, stop->text.c_str());
  std::printf(
      "[two-hosts] held %lld ticks with zero commands (%lld otherwise); simulation: command "
      "timeout %s, robot at rest %.1f s after the cut (its status lines)\n",
      held, moving_while_held, sim_timed_out ? "reported" : "NOT reported",
      rest == cut_lines.end() ? -1.0 : rest->t - sim_cut_t);
  std::printf(
      "[two-hosts] link restored: failsafe cleared %.0f ms after, first drive command "
      "%.0f ms after; %lld ticks driven since\n",
      ms_between(restore_ns, resume->stamp_ns),
      first_drive_after ? ms_between(restore_ns, first_drive_after->stamp_ns) : -1.0,
      driving_after);

  // The staleness limit: an input that stops stops the robot on the 3rd tick after its last
  // sample; the last one may have arrived a tick before the cut.
  EXPECT_LE(stop->tick - cut_tick, 4) << stop->text;
  EXPECT_GT(held, 0);
  EXPECT_EQ(moving_while_held, 0) << "drive commands while the failsafe held";
  // The simulation heard nothing during the cut either: it stopped the robot itself.
  EXPECT_TRUE(sim_timed_out) << during;
  EXPECT_NE(rest, cut_lines.end()) << "the simulated robot never came to rest\n" << during;
  // And after it: commands arrive again and the robot moves.
  EXPECT_GT(driving_after, 20) << "the controller did not drive on after the link came back";
  EXPECT_GT(moving_after, 0) << "the simulated robot did not move again\n" << after;
}

}  // namespace
}  // namespace bcnav
