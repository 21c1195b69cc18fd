// bcnav-experiment end to end: the smoke protocol over real bcnav-sim, bcnav-controller and
// bcnav-record processes (every run done and recorded, the weights of each cycle kept, the
// results and the report written); a child that fails (a malformed world) is named and stops
// the experiment with the earlier runs kept; Ctrl-C stops it with exit 130 and no child left.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "idl/mcap/mcap.hpp"
#include "tests/support/programs.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using bcnav::test::read_file;
using bcnav::test::start_program;
using bcnav::test::temp_path;
using bcnav::tools::Child;
using nlohmann::json;

namespace {

json load_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  return json::parse(in);
}

// Pids of bcnav processes whose command line names this DDS domain: what an experiment on that
// domain could have left behind.
std::vector<int> processes_on_domain(int domain) {
  std::vector<int> pids;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmd = read_file(entry.path().string() + "/cmdline");
    std::vector<std::string> args;
    std::string cur;
    for (char ch : cmd) {
      if (ch == '\0') {
        args.push_back(cur);
        cur.clear();
      } else {
        cur += ch;
      }
    }
    if (args.empty() || args[0].find("bcnav-") == std::string::npos) continue;
    if (args[0].find("bcnav-experiment") != std::string::npos) continue;
    for (std::size_t i = 0; i + 1 < args.size(); ++i)
      if (args[i] == "--domain" && args[i + 1] == std::to_string(domain))
        pids.push_back(std::stoi(name));
  }
  return pids;
}

bool is_png(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  return in.gcount() == 8 && std::string(sig, 8) == std::string("\x89PNG\r\n\x1a\n", 8);
}

}  // namespace

TEST(Experiment, SmokeProtocolRunsEveryRunAndWritesResults) {
  // Two jobs side by side, each on a domain of its own.
  const int domain = bcnav::test::test_domain(11);
  const int second = bcnav::test::test_domain(12);
  const std::string out = temp_path("experiment_smoke");
  fs::remove_all(out);
  const std::string log = temp_path("experiment_smoke.log");
  Child exp = start_program("bcnav-experiment",
                            {"--protocol", "smoke", "--out", out, "--jobs", "2", "--domain",
                             std::to_string(domain) + "," + std::to_string(second)},
                            log);
  const auto rc = exp.wait(540s);
  ASSERT_TRUE(rc.has_value()) << "still running after 540 s\n" << read_file(log);
  ASSERT_EQ(*rc, 0) << read_file(log);

  const json m = load_json(out + "/experiment.json");
  EXPECT_EQ(m["protocol"], "smoke");
  EXPECT_EQ(m["domain"], domain);
  EXPECT_FALSE(m["bcnav_version"].get<std::string>().empty());
  EXPECT_FALSE(m["simbody_version"].get<std::string>().empty());
  EXPECT_FALSE(m["opencv_version"].get<std::string>().empty());
  const auto& runs = m["runs"];
  int train = 0, test = 0, baseline = 0;
  for (const auto& r : runs) {
    const std::string id = r["id"];
    EXPECT_EQ(r["status"], "done") << id << ": " << r["error"];
    const std::string variant = r["variant"];
    if (variant == "laser" || variant == "blind") {
      ++baseline;
      EXPECT_EQ(r["phase"], "test");
    } else if (r["phase"] == "train") {
      ++train;
      EXPECT_EQ(r["mode"], r["cycle"].get<int>() < 3 ? "train-laser" : "train-cnn") << id;
      EXPECT_TRUE(fs::exists(out + "/" + r["weights_out"].get<std::string>())) << id;
    } else {
      ++test;
      EXPECT_EQ(r["weights_in"], "b8/seed1/weights/after_cycle3.bcnw");
    }
    // Every run kept its recording (complete: closed, no damage) and its logs.
    const std::string rec = out + "/" + r["recording"].get<std::string>();
    ASSERT_TRUE(fs::exists(rec)) << rec;
    EXPECT_GT(fs::file_size(rec), 0u) << rec;
    bcnav::mcap::Reader reader(rec);
    const auto summary = reader.summarize();
    EXPECT_TRUE(summary.finished) << rec;
    EXPECT_TRUE(summary.damage.empty()) << rec;
    EXPECT_GE(summary.channels.size(), 5u) << rec;
    for (const char* f : {"controller_stats", "sim_stats", "event_log"})
      EXPECT_TRUE(fs::exists(out + "/" + r[f].get<std::string>())) << id << " " << f;
    for (const char* f :
         {"bcnav-sim.log", "bcnav-controller.log", "bcnav-record.log", "commands.txt"})
      EXPECT_TRUE(fs::exists(out + "/" + r["dir"].get<std::string>() + "/" + f)) << id << " " << f;
    // Ran on one of the two jobs' domains, all three processes on the same one.
    const std::string cmds = read_file(out + "/" + r["dir"].get<std::string>() + "/commands.txt");
    const std::string on_first = "--domain " + std::to_string(domain);
    const std::string on_second = "--domain " + std::to_string(second);
    auto count = [&](const std::string& needle) {  // as a whole argument
      int n = 0;
      for (auto p = cmds.find(needle); p != std::string::npos; p = cmds.find(needle, p + 1)) {
        const char next = p + needle.size() < cmds.size() ? cmds[p + needle.size()] : '\n';
        n += next == ' ' || next == '\n';
      }
      return n;
    };
    EXPECT_TRUE(count(on_first) == 3 || count(on_second) == 3) << id << "\n" << cmds;
  }
  // The default learner (replay) trains on the paper's five worlds and then five generated
  // ones, and its buffer passes from run to run.
  EXPECT_EQ(train, 30);    // 10 worlds x 3 cycles
  EXPECT_EQ(test, 3);      // 3 test worlds x 1 episode
  EXPECT_EQ(baseline, 6);  // laser and blind in the same episodes
  int generated = 0;
  for (const auto& e : fs::directory_iterator(out + "/worlds"))
    generated += e.path().extension() == ".yaml";
  EXPECT_EQ(generated, 5);
  EXPECT_TRUE(fs::exists(out + "/b8/seed1/replay.bin"));
  for (int c = 1; c <= 3; ++c) {
    const std::string w = out + "/b8/seed1/weights/after_cycle" + std::to_string(c) + ".bcnw";
    EXPECT_TRUE(fs::exists(w) && fs::file_size(w) > 0) << w;
  }
  // config.json: only what the manifest lacks - the jobs' domains, each run's seeds and
  // command lines - in the manifest's run order.
  ASSERT_TRUE(fs::exists(out + "/config.json"));
  const json config = load_json(out + "/config.json");
  EXPECT_EQ(config.at("domains"), json({domain, second}));
  EXPECT_FALSE(config.contains("protocol")) << "the manifest's";
  ASSERT_EQ(config.at("runs").size(), runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const json& c = config["runs"][i];
    EXPECT_EQ(c.at("id"), runs[i]["id"]);
    EXPECT_TRUE(c.at("controller_seed").is_number_unsigned()) << c["id"];
    for (const char* args : {"record_args", "controller_args", "sim_args"})
      EXPECT_FALSE(c.at(args).empty()) << c["id"] << " " << args;
    const std::string controller = c.at("controller_args").dump();
    EXPECT_NE(controller.find("\"conv\""), std::string::npos) << c["id"] << " " << controller;
    EXPECT_NE(controller.find("\"sector-min\""), std::string::npos) << c["id"];
  }

  // Results over the runs (tools/analysis), and the report when it is built.
  const std::string output = read_file(log);
  ASSERT_TRUE(fs::exists(out + "/results.json")) << output;
  ASSERT_TRUE(fs::exists(out + "/results.md")) << output;
  const std::string results_json = read_file(out + "/results.json");
  EXPECT_FALSE(json::parse(results_json, nullptr, false).is_discarded()) << results_json;
  const json results = json::parse(results_json, nullptr, false);
  EXPECT_EQ(results.value("runs_total", -1), 39);
  EXPECT_TRUE(results["skipped"].empty()) << results["skipped"].dump();
  EXPECT_EQ(results["episodes"].size(), 9u);  // 3 test episodes and 6 of the baselines
  const std::string results_md = read_file(out + "/results.md");
  for (const char* s : {"b8", "test_boxes_room", "test_maze", "test_u_shape"}) {
    EXPECT_NE(results_json.find(s), std::string::npos) << s;
    EXPECT_NE(results_md.find(s), std::string::npos) << s;
  }
  if (fs::exists(bcnav::test::bin_dir() + "/bcnav-report")) {
    ASSERT_TRUE(fs::exists(out + "/report/index.html")) << output;
    int pngs = 0;
    for (const auto& e : fs::recursive_directory_iterator(out + "/report")) {
      if (e.path().extension() != ".png") continue;
      ++pngs;
      EXPECT_TRUE(is_png(e.path())) << e.path();
    }
    EXPECT_GT(pngs, 0);
    // Every figure the page shows is there.
    const std::string html = read_file(out + "/report/index.html");
    const std::regex img(R"re(<img src="([^"]+)")re");
    int shown = 0;
    for (auto it = std::sregex_iterator(html.begin(), html.end(), img);
         it != std::sregex_iterator(); ++it, ++shown) {
      EXPECT_TRUE(is_png(fs::path(out) / "report" / (*it)[1].str())) << (*it)[1].str();
    }
    EXPECT_GE(shown, 5) << html.substr(0, 2000);
  }
  // The table ends the terminal output.
  EXPECT_NE(output.find("variant seed world"), std::string::npos) << output;
}

TEST(Experiment, AFailingChildIsNamedAndEarlierRunsAreKept) {
  const int domain = bcnav::test::test_domain(23);
  const std::string out = temp_path("experiment_fail");
  fs::remove_all(out);
  // A world file bcnav-sim refuses: the second training world.
  const std::string bad = temp_path("malformed_world.yaml");
  std::ofstream(bad) << "version: 1\nwalls: [ this is not a wall\n";
  const std::string log = temp_path("experiment_fail.log");
  Child exp = start_program(
      "bcnav-experiment",
      {"--protocol", "smoke", "--no-baselines", "--train-worlds", "train_open_square," + bad,
       "--out", out, "--jobs", "1", "--domain", std::to_string(domain)},
      log);
  const auto rc = exp.wait(300s);
  ASSERT_TRUE(rc.has_value()) << read_file(log);
  EXPECT_EQ(*rc, 1) << read_file(log);
  const std::string output = read_file(log);
  EXPECT_NE(output.find("bcnav-sim (pid "), std::string::npos) << output;
  EXPECT_NE(output.find(bad), std::string::npos) << output;

  const json m = load_json(out + "/experiment.json");
  ASSERT_GE(m["runs"].size(), 2u);
  EXPECT_EQ(m["runs"][0]["status"], "done");
  EXPECT_EQ(m["runs"][1]["status"], "failed");
  EXPECT_NE(m["runs"][1]["error"].get<std::string>().find("bcnav-sim"), std::string::npos);
  EXPECT_EQ(m["runs"][2]["status"], "pending");
  EXPECT_TRUE(fs::exists(out + "/" + m["runs"][0]["recording"].get<std::string>()));
  EXPECT_TRUE(processes_on_domain(domain).empty());
}

TEST(Experiment, CtrlCStopsTheChildrenAndExits130) {
  const int domain = bcnav::test::test_domain(37);
  const std::string out = temp_path("experiment_sigint");
  fs::remove_all(out);
  const std::string log = temp_path("experiment_sigint.log");
  Child exp = start_program("bcnav-experiment",
                            {"--protocol", "smoke", "--segment-s", "120", "--no-baselines", "--out",
                             out, "--jobs", "1", "--domain", std::to_string(domain)},
                            log);
  // Wait until the first run's simulation is up, then give it some simulated time.
  const std::string sim_log = out + "/b8/seed1/train/c1-train_open_square/bcnav-sim.log";
  const auto deadline = std::chrono::steady_clock::now() + 120s;
  while (!fs::exists(sim_log) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(100ms);
  ASSERT_TRUE(fs::exists(sim_log)) << read_file(log);
  std::this_thread::sleep_for(5s);
  ASSERT_FALSE(processes_on_domain(domain).empty()) << "no children while the run goes?";

  const auto t0 = std::chrono::steady_clock::now();
  exp.signal(SIGINT);
  const auto rc = exp.wait(60s);
  ASSERT_TRUE(rc.has_value()) << read_file(log);
  EXPECT_EQ(*rc, 130) << read_file(log);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 30s);
  EXPECT_TRUE(processes_on_domain(domain).empty());

  const json m = load_json(out + "/experiment.json");
  EXPECT_EQ(m["runs"][0]["status"], "interrupted");
  EXPECT_NE(m["runs"][0]["error"].get<std::string>().find("interrupted"), std::string::npos);
  EXPECT_EQ(m["runs"][1]["status"], "pending");
  // The recorder was stopped with SIGINT: its file is closed, not just recovered.
  bcnav::mcap::Reader reader(out + "/" + m["runs"][0]["recording"].get<std::string>());
  EXPECT_TRUE(reader.summarize().finished);
}
