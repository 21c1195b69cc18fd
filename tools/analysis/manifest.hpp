// What an experiment ran: the protocol, the versions, and one entry per run (a simulation and a
// controller for one segment of training or one test episode) with the files it produced.
// bcnav-experiment writes it as experiment.json in its output folder as the runs go; the
// results and bcnav-report read it. Paths inside are relative to that folder, so a folder can
// be moved or archived whole.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace bcnav::tools::analysis {

// One simulation + controller run.
struct RunEntry {
  std::string id;       // unique, e.g. "b8/seed1/train/c1-w2-train_l_shape"; also its folder
  std::string variant;  // what is compared in the results: "b8", "b12", "b24", "g24", or the
                        // baselines "laser" (upper bound) and "blind" (ignores perception)
  std::string cells;    // the controller's --cells
  std::string policy;   // the driver in CNN modes: paper | clearance | laser | blind
  std::string infer;    // float | int8
  std::uint64_t seed = 1;
  std::string phase;       // "train" | "test"
  int cycle = 0;           // training cycle 1..3; 0 for test runs
  std::string mode;        // the controller's --mode: train-laser | train-cnn | test
  std::string world;       // the world's name
  std::string world_path;  // what bcnav-sim was given (a built-in name or a file)
  int spawn = 0;
  int episode = 0;        // test: index of the episode in its world, from 0
  double duration_s = 0;  // simulated seconds asked for
  // Files, relative to the experiment folder; empty when not produced.
  std::string dir;
  std::string recording;           // MCAP written by bcnav-record
  std::string event_log;           // the controller's --log CSV
  std::string controller_stats;    // the controller's --stats JSON
  std::string sim_stats;           // bcnav-sim's --stats JSON
  std::string weights_in;          // loaded by the controller (empty: fresh network)
  std::string weights_out;         // saved by the controller at the end
  std::string status = "pending";  // pending | done | failed | interrupted
  std::string error;               // for failed / interrupted: which process, what happened
  // Attempts whose processes never connected (no tick) and were started again, oldest first:
  // each one's error; their logs are in <dir>/attempt-<n>/.
  std::vector<std::string> startup_failures;
  double wall_s = 0;
};

struct Manifest {
  std::string protocol;       // "paper", "default", "smoke", or "custom"
  double segment_s = 0;       // T: simulated seconds per training world and cycle
  int cycles = 3;             // training cycles (each run's mode says who drove it)
  double test_episode_s = 0;  // simulated seconds per test episode
  int test_episodes_per_world = 1;
  std::vector<std::string> train_worlds;  // as given to bcnav-sim
  std::vector<std::string> test_worlds;
  std::vector<std::string> variants;  // cell kinds trained and tested: b8, b12, ...
  std::vector<std::uint64_t> seeds;
  std::string infer = "float";
  std::string policy;  // the CNN driver of the variants
  int domain = 0;
  std::string command;      // the command line that ran it
  std::string started_utc;  // ISO 8601
  // Versions: bcnav (version and git revision), the middleware and the libraries.
  std::string bcnav_version, bcnav_revision, fastdds_version, opencv_version, simbody_version;
  std::vector<RunEntry> runs;
};

// JSON (experiment.json). read_manifest throws std::runtime_error naming the file and what is
// wrong (missing, not JSON, a field of the wrong type).
void write_manifest(const Manifest& m, const std::string& path);
Manifest read_manifest(const std::string& path);

}  // namespace bcnav::tools::analysis
