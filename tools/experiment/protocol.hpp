// The experiment's plan: from the resolved options, the ordered list of runs (training
// segments and test episodes) with every file and every command-line argument each run needs.
// Pure: no process is started and no file is touched here, so the plan is unit-testable and
// `--dry-run` can print it.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "tools/analysis/manifest.hpp"

namespace bcnav::tools::experiment {

// The numbers that name a protocol in the paper's terms.
struct ProtocolTimes {
  double segment_s = 30;       // T: simulated seconds per training world and cycle
  double test_episode_s = 30;  // simulated seconds per test episode
  int episodes_per_world = 2;  // test episodes in each test world
};

// paper: T = 180 s, 4 episodes of 180 s; default: 30 s, 2 of 30 s; smoke: 4 s, 1 of 5 s.
// Throws std::invalid_argument for any other name.
ProtocolTimes protocol_times(const std::string& name);

inline const std::vector<std::string>& default_train_worlds() {
  static const std::vector<std::string> w{"train_open_square", "train_corridors", "train_pillars",
                                          "train_l_shape", "train_partitions"};
  return w;
}
inline const std::vector<std::string>& default_test_worlds() {
  static const std::vector<std::string> w{"test_boxes_room", "test_maze", "test_u_shape"};
  return w;
}

// Training worlds generated for this experiment (bcnav::sim::generate_world, see
// generated_worlds.hpp): `count` worlds of the set `seed`, written to `dir`, trained on instead
// of the list (mode "replace") or after it ("add"). count 0: none.
struct GeneratedTrainWorlds {
  int count = 0;
  std::uint64_t seed = 1;
  std::string mode;                // "replace" | "add"
  std::string dir;                 // absolute: <out>/worlds
  std::vector<std::string> files;  // absolute, in training order
};

struct Config {
  std::string protocol = "default";  // or "custom" once a time or a world list is overridden
  ProtocolTimes times;
  int cycles = 3;      // training cycles over the training worlds
  int cnn_cycles = 1;  // the last this many CNN-driven (under the safety layer), the rest laser
  std::vector<std::string> train_worlds = default_train_worlds();
  std::vector<std::string> test_worlds = default_test_worlds();
  GeneratedTrainWorlds generated;        // already in train_worlds once generated
  std::vector<std::string> cells{"b8"};  // one variant each
  std::vector<std::uint64_t> seeds{1};
  std::string infer = "float";
  std::string policy = "clearance";  // the CNN driver
  std::string sampling = "ray";      // a boundary cell's distance: ray (the paper) | sector-min
  bool baselines = true;             // "laser" and "blind" variants, test episodes only
  bool record = true;                // bcnav-record per run
  int domain = 0;
  std::string learner = "replay";         // how the CNN learns: learner_preset()
  std::vector<std::string> learner_args;  // more controller arguments for the training runs
  std::string secure_dir{};  // --secure (absolute): every child gets --secure DIR; empty: off
};

// A way of learning, as the controller's arguments and what it trains on. `paper`: the paper's
// network (256 px) and its online SGD, one sample at a time, two passes, on the paper's five
// worlds with its one-ray labels. `replay` (the default): the ConvNet at 64 px trained from a
// replay buffer with augmentation, AdamW and weight averaging, on sector-minimum labels, in the
// paper's five worlds and then five generated ones (docs/results.md says why, measured).
struct LearnerPreset {
  std::vector<std::string> net_args;    // every run of a variant, tests and baselines too
  std::vector<std::string> train_args;  // training runs only
  int camera_px = 0;                    // the simulation's camera (0: its default, 256)
  bool replay_file = false;             // the replay buffer passes from run to run
  // What the way of learning also takes, unless the command line says otherwise: the labels'
  // sampling (--sampling) and generated worlds to train on after the training list
  // (--add-generated-train-worlds).
  std::string sampling = "ray";
  int generated_train_worlds = 0;
};
// Throws std::invalid_argument for an unknown name.
LearnerPreset learner_preset(const std::string& name);

// A world's name as the results show it: the built-in name, or a file's stem.
std::string world_name(const std::string& name_or_path);

struct PlannedRun {
  analysis::RunEntry entry;  // status "pending"; paths relative to the experiment folder
  std::vector<std::string> controller_args;  // without the program
  std::vector<std::string> sim_args;
  std::vector<std::string> record_args;  // empty with record = false
  // After this run, its weights_out is copied here (relative): the end of a training cycle.
  std::string copy_weights_to;
  int run_index = 0;  // among its variant and seed, from 0
  // Index in the plan of the run that must be done before this one starts (-1: none): a
  // training run needs the weights of the one before it, a test episode those of the last
  // training run. Runs without a dependency between them may run side by side (--jobs).
  int depends_on = -1;
  std::uint64_t controller_seed = 0, sim_seed = 0;
};

// `spawn_count(world)` gives a world's number of spawn poses (0 when it cannot be loaded: the
// plan then uses the episode index and lets bcnav-sim refuse the world).
std::vector<PlannedRun> plan_runs(const Config& c,
                                  const std::function<int(const std::string&)>& spawn_count);

// For each run, the simulated seconds from its start to the end of the longest chain of runs
// that wait for it (itself included): the scheduler starts the ready run with the most first,
// so that four variants' training chains on three jobs interleave instead of the last chain
// starting when the first has finished.
std::vector<double> critical_path_s(const std::vector<PlannedRun>& runs);

// The run moved to another DDS domain: the value after every "--domain" in its command lines
// (a side-by-side job runs on a domain of its own).
PlannedRun on_domain(PlannedRun run, int domain);

// Relative path of a variant's weights after training cycle `cycle`.
std::string weights_after_cycle(const std::string& variant, std::uint64_t seed, int cycle);

}  // namespace bcnav::tools::experiment
