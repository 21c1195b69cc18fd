// bcnav-sim and bcnav-controller as two processes over DDS: the whole stack.
//  - lockstep: 60 s of simulated time in a training world with the laser policy: no wall
//    contact, the network learns, and a second run gives bit-identical drive commands;
//  - real time: both follow the wall clock, the learner trains on its own thread and hands
//    weights over, and the loop keeps its period;
//  - a lost simulation stops the robot and the status says why;
//  - a second controller on the domain is refused while the first drives.
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/programs.hpp"

namespace bcnav {
namespace {

using namespace std::chrono_literals;
using test::json_int;
using test::read_file;
using test::start_program;
using test::temp_path;
using tools::Child;

struct LogRow {
  std::string kind;
  long long stamp_ns = 0;
  double v[4] = {};
  std::string line;  // as written: the determinism check compares these exactly
};

std::vector<LogRow> read_log(const std::string& path) {
  std::vector<LogRow> rows;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    LogRow r;
    r.line = line;
    std::stringstream ss(line);
    std::string field;
    std::getline(ss, r.kind, ',');
    std::getline(ss, field, ',');
    r.stamp_ns = std::stoll(field);
    std::getline(ss, field, ',');  // tick
    for (double& v : r.v) {
      std::getline(ss, field, ',');
      v = std::stod(field);
    }
    rows.push_back(r);
  }
  return rows;
}

double json_number(const std::string& json, const std::string& key) {
  const std::regex re("\"" + key + "\": ([-+0-9.eE]+)");
  std::smatch m;
  if (!std::regex_search(json, m, re)) return std::nan("");
  return std::stod(m[1].str());
}

struct StackRun {
  std::vector<LogRow> log;
  std::string controller_stats, sim_stats, controller_out, sim_out;
};

StackRun run_lockstep(int domain, double seconds, const std::string& tag) {
  StackRun r;
  const std::string events = temp_path(tag + "_events.csv");
  const std::string cstats = temp_path(tag + "_controller.json");
  const std::string sstats = temp_path(tag + "_sim.json");
  const std::string clog = temp_path(tag + "_controller.log");
  const std::string slog = temp_path(tag + "_sim.log");
  const std::string duration = std::to_string(seconds);
  Child controller =
      start_program("bcnav-controller",
                    {"--domain", std::to_string(domain), "--clock", "lockstep", "--mode",
                     "train-laser", "--cells", "b8", "--duration", duration, "--log", events,
                     "--stats", cstats, "--score-untrained", "--print-every", "10"},
                    clog);
  Child sim = start_program(
      "bcnav-sim",
      {"--domain", std::to_string(domain), "--clock", "lockstep", "--world", "train_open_square",
       "--duration", duration, "--stats", sstats, "--print-every", "10"},
      slog);
  const auto c = controller.wait(300s);
  const auto s = sim.wait(30s);
  r.controller_out = read_file(clog);
  r.sim_out = read_file(slog);
  EXPECT_EQ(c, 0) << r.controller_out;
  EXPECT_EQ(s, 0) << r.sim_out;
  r.log = read_log(events);
  r.controller_stats = read_file(cstats);
  r.sim_stats = read_file(sstats);
  return r;
}

double mean_of(const std::vector<LogRow>& log, const std::string& kind, int value, double from_s,
               double to_s) {
  double sum = 0.0;
  int n = 0;
  for (const LogRow& r : log) {
    const double t = static_cast<double>(r.stamp_ns) * 1e-9;
    if (r.kind == kind && t >= from_s && t < to_s) {
      sum += r.v[value];
      ++n;
    }
  }
  return n ? sum / n : std::nan("");
}

TEST(ControllerLockstep, SixtySecondsOfLaserTrainingWithoutContactAndReproducible) {
  const int domain = test::test_domain(41);
  const StackRun a = run_lockstep(domain, 60.0, "a");
  ASSERT_FALSE(a.log.empty()) << a.controller_out;

  // Every tick answered: 60 s at 20 Hz.
  EXPECT_EQ(json_int(a.controller_stats, "ticks"), 1200) << a.controller_stats;
  EXPECT_EQ(json_int(a.sim_stats, "ticks"), 1200) << a.sim_stats;
  EXPECT_EQ(json_int(a.controller_stats, "failsafe_ticks"), 0) << a.controller_stats;
  // Training at 2 Hz: 120 samples, each two SGD passes, on frames with laser labels.
  EXPECT_EQ(json_int(a.controller_stats, "trained"), 120) << a.controller_stats;
  // The laser policy keeps the robot off the walls.
  EXPECT_EQ(json_int(a.sim_stats, "contacts_total"), 0) << a.sim_stats;
  EXPECT_EQ(json_int(a.controller_stats, "contacts"), 0) << a.controller_stats;

  // Learning: over the last 20 s the network's loss on each new frame (before training on it)
  // is below the loss of the untrained initial network on the very same frames.
  const double first_trained = mean_of(a.log, "train", 0, 0.0, 20.0);
  const double last_trained = mean_of(a.log, "train", 0, 40.0, 60.0);
  const double last_untrained = mean_of(a.log, "train", 3, 40.0, 60.0);
  std::printf(
      "training loss: first 20 s %.4f, last 20 s %.4f (untrained network on the last "
      "20 s frames: %.4f)\n",
      first_trained, last_trained, last_untrained);
  EXPECT_LT(last_trained, last_untrained);

  // Determinism: the same run again gives bit-identical drive commands.
  const StackRun b = run_lockstep(domain, 60.0, "b");
  std::vector<std::string> da, db;
  for (const LogRow& r : a.log) {
    if (r.kind == "drive") da.push_back(r.line);
  }
  for (const LogRow& r : b.log) {
    if (r.kind == "drive") db.push_back(r.line);
  }
  ASSERT_EQ(da.size(), 1200u);
  ASSERT_EQ(da.size(), db.size());
  for (std::size_t i = 0; i < da.size(); ++i) {
    ASSERT_EQ(da[i], db[i]) << "first divergence at drive command " << i;
  }
  EXPECT_EQ(json_int(a.controller_stats, "trained"), json_int(b.controller_stats, "trained"));
  const auto digest = [](const std::string& json) {
    const auto at = json.find("\"drive_digest\"");
    return at == std::string::npos ? std::string() : json.substr(at, 40);
  };
  EXPECT_EQ(digest(a.controller_stats), digest(b.controller_stats));
}

TEST(ControllerLockstep, WaitsForALateSimulationAndSaysSo) {
  const int domain = test::test_domain(43);
  const std::string clog = temp_path("late_controller.log");
  Child controller =
      start_program("bcnav-controller",
                    {"--domain", std::to_string(domain), "--clock", "lockstep", "--duration", "2",
                     "--print-every", "0", "--lockstep-patience", "0.5"},
                    clog);
  std::this_thread::sleep_for(6s);  // no simulation yet: the controller must wait, not exit
  EXPECT_FALSE(controller.wait(10ms).has_value()) << read_file(clog);
  EXPECT_NE(read_file(clog).find("no simulation clock"), std::string::npos) << read_file(clog);
  Child sim = start_program("bcnav-sim",
                            {"--domain", std::to_string(domain), "--clock", "lockstep",
                             "--duration", "2", "--print-every", "0"},
                            temp_path("late_sim.log"));
  EXPECT_EQ(controller.wait(120s), 0) << read_file(clog);
  EXPECT_EQ(sim.wait(30s), 0);
}

TEST(ControllerLockstep, FollowsASimulationThatRestarts) {
  const int domain = test::test_domain(47);
  const std::string cstats = temp_path("restart_controller.json");
  const std::string clog = temp_path("restart_controller.log");
  Child controller =
      start_program("bcnav-controller",
                    {"--domain", std::to_string(domain), "--clock", "lockstep", "--duration", "6",
                     "--stats", cstats, "--print-every", "0", "--lockstep-patience", "0.5"},
                    clog);
  {
    Child first = start_program("bcnav-sim",
                                {"--domain", std::to_string(domain), "--clock", "lockstep",
                                 "--duration", "3", "--print-every", "0"},
                                temp_path("restart_sim1.log"));
    ASSERT_EQ(first.wait(120s), 0) << read_file(temp_path("restart_sim1.log"));
  }
  // A new simulation: its time starts again at 0, and the controller must answer it.
  Child second = start_program("bcnav-sim",
                               {"--domain", std::to_string(domain), "--clock", "lockstep",
                                "--duration", "10", "--print-every", "0"},
                               temp_path("restart_sim2.log"));
  EXPECT_EQ(controller.wait(120s), 0) << read_file(clog);
  second.signal(SIGTERM);
  second.wait(20s);
  const std::string stats = read_file(cstats);
  EXPECT_EQ(json_int(stats, "clock_restarts"), 1) << stats << read_file(clog);
  EXPECT_EQ(json_int(stats, "ticks"), 120) << stats;  // 3 s with each simulation
}

TEST(ControllerRealtime, FollowsTheWallClockWithTheLearnerOnItsOwnThread) {
  const int domain = test::test_domain(45);
  const std::string cstats = temp_path("rt_controller.json");
  const std::string clog = temp_path("rt_controller.log");
  Child sim = start_program("bcnav-sim",
                            {"--domain", std::to_string(domain), "--clock", "realtime",
                             "--duration", "20", "--print-every", "0"},
                            temp_path("rt_sim.log"));
  Child controller = start_program("bcnav-controller",
                                   {"--domain", std::to_string(domain), "--clock", "realtime",
                                    "--duration", "8", "--stats", cstats, "--print-every", "0"},
                                   clog);
  EXPECT_EQ(controller.wait(120s), 0) << read_file(clog);
  sim.signal(SIGTERM);
  sim.wait(20s);
  const std::string stats = read_file(cstats);
  const long long ticks = json_int(stats, "ticks");
  const long long skipped = json_int(stats, "skipped_cycles");
  // 8 s at 20 Hz: every period is either run or counted as skipped.
  EXPECT_EQ(ticks + skipped, 160) << stats;
  EXPECT_GE(ticks, 120) << stats;  // wide: a shared 2-core machine
  // The learner thread trained and the loop took its weights over at tick boundaries.
  EXPECT_GE(json_int(stats, "trained"), 4) << stats << read_file(clog);
  EXPECT_GE(json_int(stats, "weight_swaps"), 1) << stats;
  // Until discovery has matched and the first samples arrive the robot is held (how long that
  // takes depends on the machine); after that it drives.
  EXPECT_LT(json_int(stats, "failsafe_ticks"), 100) << stats << read_file(clog);
  EXPECT_LE(json_int(stats, "failsafe_events"), 2) << stats << read_file(clog);
  EXPECT_TRUE(std::isfinite(json_number(stats, "mean_frame_loss"))) << stats;
}

// Polls `path` until its text matches `pattern`; false on timeout.
bool log_matches(const std::string& path, const std::regex& pattern,
                 std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (std::regex_search(read_file(path), pattern)) return true;
    std::this_thread::sleep_for(100ms);
  }
  return false;
}

// A second controller started by mistake on the same domain: the simulation keeps following
// the one that drives, refuses the other's commands and says so; once the first has gone, a
// newcomer takes the drive (a restart).
TEST(ControllerRealtime, ASecondControllerIsRefusedWhileTheFirstDrives) {
  const int domain = test::test_domain(49);
  const std::string d = std::to_string(domain);
  const std::string slog = temp_path("second_sim.log");
  const std::string sstats = temp_path("second_sim.json");
  Child sim = start_program("bcnav-sim",
                            {"--domain", d, "--clock", "realtime", "--duration", "60",
                             "--print-every", "1", "--stats", sstats},
                            slog);
  Child first = start_program(
      "bcnav-controller",
      {"--domain", d, "--clock", "realtime", "--duration", "18", "--print-every", "0"},
      temp_path("second_first.log"));
  // The first one drives before the second one starts.
  ASSERT_TRUE(log_matches(slog, std::regex("drive [1-9]"), 60s)) << read_file(slog);
  Child second =
      start_program("bcnav-controller",
                    {"--domain", d, "--clock", "realtime", "--duration", "6", "--print-every", "0"},
                    temp_path("second_second.log"));
  EXPECT_EQ(second.wait(60s), 0) << read_file(temp_path("second_second.log"));
  EXPECT_TRUE(test::log_shows(slog, {"a second controller"}, 5s)) << read_file(slog);
  EXPECT_EQ(first.wait(60s), 0) << read_file(temp_path("second_first.log"));
  // The first has gone: a newcomer takes over.
  Child third =
      start_program("bcnav-controller",
                    {"--domain", d, "--clock", "realtime", "--duration", "3", "--print-every", "0"},
                    temp_path("second_third.log"));
  EXPECT_EQ(third.wait(60s), 0) << read_file(temp_path("second_third.log"));
  EXPECT_TRUE(test::log_shows(slog, {"controller restarted"}, 5s)) << read_file(slog);
  sim.signal(SIGTERM);
  ASSERT_EQ(sim.wait(20s), 0) << read_file(slog);
  const std::string stats = read_file(sstats);
  std::printf("[second-controller] sim commands: %s\n",
              stats.substr(stats.find("\"commands\"")).substr(0, 200).c_str());
  // The second one's commands once it had discovered the simulation (up to 6 s of them).
  EXPECT_GT(json_int(stats, "foreign"), 0) << stats;
  EXPECT_EQ(json_int(stats, "peer_resets"), 1) << stats << read_file(slog);  // the third only
}

TEST(ControllerSignals, SigtermStopsCleanlyAndSavesTheWeights) {
  const std::string weights = temp_path("sigterm.bcnw");
  const std::string log = temp_path("sigterm.log");
  const std::string events = temp_path("sigterm_events.csv");
  Child c = start_program(
      "bcnav-controller",
      {"--hal", "loopback", "--print-every", "0", "--save-weights", weights, "--log", events}, log);
  // Until it has trained at least once (the log's first train record).
  const auto deadline = std::chrono::steady_clock::now() + 120s;
  while (read_file(events).find("\ntrain,") == std::string::npos &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(100ms);
  }
  c.signal(SIGTERM);
  EXPECT_EQ(c.wait(60s), 0) << read_file(log);
  EXPECT_NE(read_file(log).find("signal: stopping"), std::string::npos) << read_file(log);
  EXPECT_NE(read_file(log).find("weights saved"), std::string::npos) << read_file(log);
  ASSERT_TRUE(std::filesystem::exists(weights));
  // The saved file loads into the same network.
  Child again = start_program(
      "bcnav-controller",
      {"--hal", "loopback", "--print-every", "0", "--duration", "0.5", "--weights", weights},
      temp_path("sigterm_reload.log"));
  EXPECT_EQ(again.wait(120s), 0) << read_file(temp_path("sigterm_reload.log"));
}

TEST(ControllerWeights, AFileOfAnotherNetworkOrADamagedOneIsRefusedNamingWhy) {
  const std::string b12 = temp_path("b12.bcnw");
  {
    Child save = start_program("bcnav-controller",
                               {"--hal", "loopback", "--cells", "b12", "--duration", "0.5",
                                "--print-every", "0", "--save-weights", b12},
                               temp_path("save.log"));
    ASSERT_EQ(save.wait(120s), 0) << read_file(temp_path("save.log"));
  }
  {
    const std::string log = temp_path("wrong_arch.log");
    Child load = start_program("bcnav-controller",
                               {"--hal", "loopback", "--cells", "b8", "--duration", "0.5",
                                "--print-every", "0", "--weights", b12},
                               log);
    EXPECT_EQ(load.wait(120s), 2) << read_file(log);
    const std::string out = read_file(log);
    EXPECT_NE(out.find("holds paper_arch(12)"), std::string::npos) << out;
    EXPECT_NE(out.find("needs paper_arch(8)"), std::string::npos) << out;
  }
  {
    // Cut the file short: the loader says it is truncated, and the controller does not start.
    std::filesystem::resize_file(b12, std::filesystem::file_size(b12) / 2);
    const std::string log = temp_path("truncated.log");
    Child load = start_program("bcnav-controller",
                               {"--hal", "loopback", "--cells", "b12", "--duration", "0.5",
                                "--print-every", "0", "--weights", b12},
                               log);
    EXPECT_EQ(load.wait(120s), 2) << read_file(log);
    EXPECT_NE(read_file(log).find("truncated"), std::string::npos) << read_file(log);
  }
}

}  // namespace
}  // namespace bcnav
