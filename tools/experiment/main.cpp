// bcnav-experiment: the paper's protocol over processes. Options -> plan (protocol.cpp) ->
// one run after another (run_executor.cpp), the manifest rewritten after each, results and
// the report at the end - also after a failure or Ctrl-C, over what finished.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <map>
#include <opencv2/core/version.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bcnav_version.hpp"
#include "hal/common/stop_signal.hpp"
#include "idl/wire/participant.hpp"
#include "sim_backend/world/world_loader.hpp"
#include "tools/analysis/manifest.hpp"
#include "tools/analysis/results.hpp"
#include "tools/common/child.hpp"
#include "tools/common/domain_claim.hpp"
#include "tools/experiment/config.hpp"
#include "tools/experiment/generated_worlds.hpp"
#include "tools/experiment/monitor.hpp"
#include "tools/experiment/progress.hpp"
#include "tools/experiment/protocol.hpp"
#include "tools/experiment/run_executor.hpp"
#include "tools/experiment/scheduler.hpp"

namespace fs = std::filesystem;
namespace ex = bcnav::tools::experiment;
namespace an = bcnav::tools::analysis;

namespace {

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return b;
}

std::string self_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? "." : exe.parent_path().string();
}

// A world given as a file is made absolute: the children run in the experiment folder.
std::string resolve_world(const std::string& w) {
  const bool is_file = w.find('/') != std::string::npos || fs::path(w).has_extension();
  return is_file ? fs::absolute(w).lexically_normal().string() : w;
}

// Each world is loaded once (a load makes its textures): the plan asks for every run.
int spawn_count(const std::string& world) {
  static std::map<std::string, int> known;
  if (const auto it = known.find(world); it != known.end()) return it->second;
  int n = 0;
  try {
    n = static_cast<int>(bcnav::sim::load_world(world).spawns.size());
  } catch (const std::exception&) {
    n = 0;  // bcnav-sim will refuse it and say why; the run then fails with that message
  }
  known[world] = n;
  return n;
}

// Results over what finished; never throws (a results bug must not hide the runs' outcome).
// The report generator is looked for next to this binary (the same build), not in --bin-dir.
void results_and_report(const an::Manifest& m, const std::string& out, const std::string& bin) {
  try {
    const an::Results r = an::compute_results(m, out);
    an::write_results(r, out);
    std::printf("\n%s\n", an::format_results_table(r).c_str());
    std::printf("results: %s/results.json, %s/results.md\n", out.c_str(), out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bcnav-experiment: results failed: %s\n", e.what());
  }
  const std::string report = bin + "/bcnav-report";
  if (access(report.c_str(), X_OK) != 0) return;
  try {
    const std::string log = out + "/report.log";
    std::printf("bcnav-report %s (it reads every recording again; Ctrl-C skips it)\n", out.c_str());
    std::fflush(stdout);
    bcnav::tools::Child child("bcnav-report", report, {out}, out, log);
    // No time limit: a paper-protocol folder holds 15 GB of recordings (about 10 min here).
    while (!child.wait_for(std::chrono::seconds(1)) && !bcnav::hal::stop_requested()) {
    }
    if (!child.exited()) {
      child.stop(std::chrono::seconds(2));
      std::fprintf(stderr,
                   "bcnav-experiment: bcnav-report stopped; run it again with: "
                   "bcnav-report %s\n",
                   out.c_str());
    } else if (child.status() != 0) {
      std::fprintf(stderr, "bcnav-experiment: bcnav-report failed (%s):\n%s",
                   child.describe_status().c_str(), child.log_tail().c_str());
    } else {
      std::printf("report: %s/report/index.html\n", out.c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bcnav-experiment: %s\n", e.what());
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "bcnav-experiment: the paper's protocol - training cycles in the training worlds "
      "(laser-driven, then CNN-driven), test episodes in unseen worlds, with laser and "
      "blind baselines - over bcnav-sim, bcnav-controller and bcnav-record processes"};
  std::string protocol = "default", domain = "auto", record = "all", out = "out/experiment";
  std::string bin_dir = self_dir();
  double segment_s = -1, test_episode_s = -1;
  int episodes = -1, hang_s = 30;
  // One job per core: a lockstep run keeps about one core busy (measured in docs/experiment.md).
  int jobs = static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 8u));
  ex::Config c;
  std::vector<std::string> train_worlds, test_worlds, extra_train, extra_test;
  bool no_baselines = false, dry_run = false;
  app.add_option("--protocol", protocol,
                 "paper (T=180 s, 4x180 s tests) | default (30 s, 2x30 s) "
                 "| smoke (4 s, 1x5 s)")
      ->check(CLI::IsMember({"paper", "default", "smoke"}))
      ->capture_default_str();
  app.add_option("--segment-s", segment_s, "override T: simulated seconds per world and cycle")
      ->check(CLI::PositiveNumber);
  app.add_option("--test-episode-s", test_episode_s, "override: simulated seconds per test episode")
      ->check(CLI::PositiveNumber);
  app.add_option("--episodes-per-world", episodes, "override: test episodes per test world")
      ->check(CLI::Range(1, 1000));
  app.add_option("--cells", c.cells, "variants, comma list: b8,b12,b24,g24 (each trained fresh)")
      ->delimiter(',')
      ->check(CLI::IsMember({"b8", "b12", "b24", "g24", "hd12"}))
      ->capture_default_str();
  app.add_option("--seeds", c.seeds, "experiment seeds, comma list")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--infer", c.infer, "float | int8")
      ->check(CLI::IsMember({"float", "int8"}))
      ->capture_default_str();
  app.add_option("--sampling", c.sampling,
                 "a boundary cell's distance: ray (the ray in its direction, the paper) | "
                 "sector-min (the nearest return in its sector); default: the learner's "
                 "(replay: sector-min, paper: ray)")
      ->check(CLI::IsMember({"ray", "sector-min"}));
  app.add_option("--policy", c.policy, "the CNN driver: clearance | paper")
      ->check(CLI::IsMember({"clearance", "paper"}))
      ->capture_default_str();
  app.add_option("--train-worlds", train_worlds,
                 "replace the training worlds: comma list of built-in names or .yaml files")
      ->delimiter(',');
  app.add_option("--test-worlds", test_worlds,
                 "replace the test worlds: comma list of built-in names or .yaml files")
      ->delimiter(',');
  app.add_option("--add-train-worlds", extra_train, "append training worlds (names or files)")
      ->delimiter(',');
  app.add_option("--add-test-worlds", extra_test, "append test worlds (names or files)")
      ->delimiter(',');
  app.add_option("--out", out, "experiment folder")->capture_default_str();
  app.add_option("--domain", domain,
                 "DDS domains: auto (one per job, the first free in 30..99, lock files), N (N, "
                 "N+1, ... for the jobs) or N,M,...")
      ->capture_default_str();
  app.add_flag("--no-baselines", no_baselines, "skip the laser and blind baselines");
  app.add_option("--record", record, "all | none: an MCAP recording of each run")
      ->check(CLI::IsMember({"all", "none"}))
      ->capture_default_str();
  app.add_option("--bin-dir", bin_dir, "where bcnav-sim, bcnav-controller, bcnav-record are")
      ->capture_default_str();
  app.add_option("--hang-s", hang_s, "wall seconds without simulated progress that count as a hang")
      ->check(CLI::Range(2, 3600))
      ->capture_default_str();
  app.add_option("--jobs", jobs,
                 "runs side by side, each job on a DDS domain of its own (a lockstep run keeps "
                 "about one core busy)")
      ->check(CLI::Range(1, 16))
      ->capture_default_str();
  std::string learner_args;
  app.add_option("--learner", c.learner,
                 "how the CNN learns: replay (ours: the ConvNet, replay buffer, augmentation, "
                 "AdamW, weight averaging; sector-min labels; 5 generated worlds after the "
                 "paper's five) | paper (the paper's network and online SGD, ray labels, its "
                 "five worlds)")
      ->check(CLI::IsMember({"paper", "replay"}))
      ->capture_default_str();
  app.add_option("--learner-args", learner_args,
                 "more bcnav-controller arguments for the training runs, e.g. \"--updates 2\"");
  int generated_count = 0, add_generated_count = 0;
  std::uint64_t generated_seed = 1;
  app.add_option("--generated-train-worlds", generated_count,
                 "train on N generated worlds (bcnav-world generate) instead of the paper's five; "
                 "written to <out>/worlds/")
      ->check(CLI::Range(1, 1000));
  app.add_option("--add-generated-train-worlds", add_generated_count,
                 "train on the training worlds, then on N generated worlds (<out>/worlds/)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--generated-seed", generated_seed, "seed of the generated worlds")
      ->capture_default_str();
  app.add_option("--cnn-cycles", c.cnn_cycles,
                 "training cycles, counted from the last, in which the CNN drives under the "
                 "safety layer (the others: the laser); the paper: 1")
      ->check(CLI::Range(0, 3))
      ->capture_default_str();
  app.add_flag("--dry-run", dry_run, "print the runs and their command lines, start nothing");
  app.add_option("--secure", c.secure_dir,
                 "DDS-Security folder (tools/make-secure-dir.sh): every child gets --secure DIR "
                 "and its role's identity; the monitor reads as the inspector");
  CLI11_PARSE(app, argc, argv);
  if (!c.secure_dir.empty()) {
    // The children run in the experiment folder; a bad folder is refused before any run.
    c.secure_dir = fs::absolute(c.secure_dir).lexically_normal().string();
    try {
      for (const std::string_view id : bcnav::wire::kSecureIdentities) {
        (void)bcnav::wire::secure_files(c.secure_dir, std::string(id));
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bcnav-experiment: %s\n", e.what());
      return 2;
    }
  }
  // The way of learning brings its labels and its extra training worlds unless the command
  // line says otherwise.
  const ex::LearnerPreset preset = ex::learner_preset(c.learner);
  if (app.count("--sampling") == 0) c.sampling = preset.sampling;
  const bool preset_worlds = generated_count == 0 &&
                             app.count("--add-generated-train-worlds") == 0 &&
                             preset.generated_train_worlds > 0;
  if (preset_worlds) add_generated_count = preset.generated_train_worlds;
  if (generated_count > 0 &&
      (add_generated_count > 0 || !train_worlds.empty() || !extra_train.empty())) {
    std::fprintf(stderr,
                 "bcnav-experiment: --generated-train-worlds replaces the training worlds: "
                 "it does not go with --add-generated-train-worlds, --train-worlds or "
                 "--add-train-worlds (--add-generated-train-worlds adds to those)\n");
    return 2;
  }
  if (app.count("--generated-seed") > 0 && generated_count == 0 && add_generated_count == 0) {
    std::fprintf(stderr,
                 "bcnav-experiment: --generated-seed needs --generated-train-worlds or "
                 "--add-generated-train-worlds\n");
    return 2;
  }

  std::string command;
  for (int i = 0; i < argc; ++i) command += (i ? " " : "") + std::string(argv[i]);

  c.protocol = protocol;
  c.times = ex::protocol_times(protocol);
  {
    std::stringstream words(learner_args);
    for (std::string w; words >> w;) c.learner_args.push_back(w);
  }
  const bool custom = segment_s > 0 || test_episode_s > 0 || episodes > 0 ||
                      !train_worlds.empty() || !test_worlds.empty() || !extra_train.empty() ||
                      !extra_test.empty();
  if (segment_s > 0) c.times.segment_s = segment_s;
  if (test_episode_s > 0) c.times.test_episode_s = test_episode_s;
  if (episodes > 0) c.times.episodes_per_world = episodes;
  if (custom) c.protocol = "custom";
  if (!train_worlds.empty()) c.train_worlds = train_worlds;
  if (!test_worlds.empty()) c.test_worlds = test_worlds;
  c.train_worlds.insert(c.train_worlds.end(), extra_train.begin(), extra_train.end());
  c.test_worlds.insert(c.test_worlds.end(), extra_test.begin(), extra_test.end());
  for (auto& w : c.train_worlds) w = resolve_world(w);
  for (auto& w : c.test_worlds) w = resolve_world(w);
  c.baselines = !no_baselines;
  c.record = record == "all";
  if (std::set<std::uint64_t>(c.seeds.begin(), c.seeds.end()).size() != c.seeds.size() ||
      std::set<std::string>(c.cells.begin(), c.cells.end()).size() != c.cells.size()) {
    std::fprintf(stderr, "bcnav-experiment: --cells and --seeds must not repeat an entry\n");
    return 2;
  }
  // One domain per job: claimed ones with auto, else N, N+1, ...
  std::vector<int> domains;
  try {
    if (domain == "auto") {
      for (int j = 0; j < jobs; ++j)
        domains.push_back(bcnav::tools::claim_domain(bcnav::tools::kExperimentDomains));
    } else {
      // N[,M...]: the jobs' domains; the ones not given follow the last one given.
      std::stringstream list(domain);
      for (std::string item; std::getline(list, item, ',');) {
        std::size_t used = 0;
        const int d = std::stoi(item, &used);
        if (used != item.size() || d < 0 || d > 232) throw std::invalid_argument("");
        domains.push_back(d);
      }
      if (domains.empty()) throw std::invalid_argument("");
      while (static_cast<int>(domains.size()) < jobs) domains.push_back(domains.back() + 1);
      if (domains.back() > 232) throw std::invalid_argument("");
      jobs = static_cast<int>(domains.size());
    }
    c.domain = domains.front();
  } catch (const std::invalid_argument&) {
    std::fprintf(stderr,
                 "bcnav-experiment: --domain must be auto or domains in 0..232 (N or N,M,...), got "
                 "'%s'\n",
                 domain.c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bcnav-experiment: %s\n", e.what());
    return 1;
  }

  const std::string out_dir = fs::absolute(out).lexically_normal().string();
  // The runs start in the experiment folder: a relative --bin-dir means the caller's folder.
  bin_dir = fs::absolute(bin_dir).lexically_normal().string();
  if (generated_count > 0 || add_generated_count > 0) {
    // Written before the plan (also with --dry-run): the runs name the files, and the plan
    // reads their spawn poses.
    if (!preset_worlds) c.protocol = "custom";  // the preset's own worlds are its protocol
    c.generated.count = generated_count > 0 ? generated_count : add_generated_count;
    c.generated.seed = generated_seed;
    c.generated.mode = generated_count > 0 ? "replace" : "add";
    c.generated.dir = out_dir + "/worlds";
    try {
      for (const std::string& line : ex::generate_train_worlds(c))
        std::printf("generated %s\n", line.c_str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bcnav-experiment: %s\n", e.what());
      return 1;
    }
    std::printf("%d generated training worlds in %s\n", c.generated.count, c.generated.dir.c_str());
  }
  std::vector<ex::PlannedRun> runs;
  try {
    runs = ex::plan_runs(c, spawn_count);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bcnav-experiment: %s\n", e.what());
    return 2;
  }
  if (dry_run) {
    for (const auto& r : runs) {
      std::printf("%s  world %s spawn %d  %.0f s\n", r.entry.id.c_str(), r.entry.world_path.c_str(),
                  r.entry.spawn, r.entry.duration_s);
      auto line = [](const char* program, const std::vector<std::string>& args) {
        if (args.empty()) return;
        std::printf("    %s", program);
        for (const auto& a : args) std::printf(" %s", a.c_str());
        std::printf("\n");
      };
      line("bcnav-sim", r.sim_args);
      line("bcnav-controller", r.controller_args);
      line("bcnav-record", r.record_args);
    }
    std::printf("%zu runs on domain %d\n", runs.size(), c.domain);
    return 0;
  }
  for (const char* p : {"bcnav-sim", "bcnav-controller", "bcnav-record"}) {
    if (std::string(p) == "bcnav-record" && !c.record) continue;
    if (access((bin_dir + "/" + p).c_str(), X_OK) != 0) {
      std::fprintf(stderr, "bcnav-experiment: %s/%s not found (build it, or --bin-dir)\n",
                   bin_dir.c_str(), p);
      return 1;
    }
  }
  fs::create_directories(out_dir);

  an::Manifest m;
  m.protocol = c.protocol;
  m.segment_s = c.times.segment_s;
  m.cycles = c.cycles;
  m.test_episode_s = c.times.test_episode_s;
  m.test_episodes_per_world = c.times.episodes_per_world;
  m.train_worlds = c.train_worlds;
  m.test_worlds = c.test_worlds;
  m.variants = c.cells;
  m.seeds = c.seeds;
  m.infer = c.infer;
  m.policy = c.policy;
  m.domain = c.domain;
  m.command = command;
  m.started_utc = utc_now();
  m.bcnav_version = bcnav::kVersion;
  m.bcnav_revision = bcnav::kRevision;
  m.fastdds_version = bcnav::kFastDdsVersion;
  m.opencv_version = CV_VERSION;
  m.simbody_version = BCNAV_SIMBODY_VERSION;
  double total_sim = 0;
  for (const auto& r : runs) {
    m.runs.push_back(r.entry);
    total_sim += r.entry.duration_s;
  }
  const std::string manifest_path = out_dir + "/experiment.json";
  an::write_manifest(m, manifest_path);
  ex::write_config_file(ex::make_config_file(c, runs, domains, hang_s, out_dir, bin_dir),
                        out_dir + "/config.json");

  std::string domain_list;
  for (int d : domains) domain_list += (domain_list.empty() ? "" : ",") + std::to_string(d);
  std::printf(
      "bcnav-experiment: %zu runs, %.0f simulated s, %zu job(s) on domain %s, protocol %s, "
      "out %s\n",
      runs.size(), total_sim, domains.size(), domain_list.c_str(), c.protocol.c_str(),
      out_dir.c_str());
  std::fflush(stdout);

  bcnav::hal::install_stop_signals();
  if (c.secure_dir.empty()) {
    std::fprintf(stderr,
                 "bcnav-experiment: DDS security off: anyone on domain %s can read the sensors "
                 "and drive the robot (use --secure DIR)\n",
                 domain_list.c_str());
  }
  int exit_code = 0;
  {
    ex::Progress progress(total_sim, static_cast<int>(runs.size()),
                          static_cast<int>(domains.size()));
    ex::ExecutorOptions eo;
    eo.bin_dir = bin_dir;
    eo.out_dir = out_dir;
    eo.hang_after = std::chrono::seconds(hang_s);
    eo.secure_dir = c.secure_dir;
    exit_code = ex::run_plan(runs, m, manifest_path, eo, domains, progress);
    progress.clear();
    const double wall = progress.wall_s();
    std::printf("bcnav-experiment: %.0f simulated s in %.1f wall s (x%.2f real time)\n",
                progress.sim_done_s(), wall, wall > 0 ? progress.sim_done_s() / wall : 0.0);
  }
  results_and_report(m, out_dir, self_dir());
  std::printf("manifest: %s\n", manifest_path.c_str());
  return exit_code;
}
