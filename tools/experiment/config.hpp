// config.json in the experiment folder: what the manifest (experiment.json) does not hold -
// the resolved options that are not in it, the jobs' domains, each run's seeds and the command
// lines its three processes are started with - so the two together say how every run was made.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tools/experiment/protocol.hpp"

namespace bcnav::tools::experiment {

// One run, by its manifest id.
struct RunCommands {
  std::string id;
  std::uint64_t controller_seed = 0;
  std::uint64_t sim_seed = 0;
  // Arguments without the program, on the first job's domain: a run on another job goes on
  // that job's domain instead (its folder's commands.txt has the lines as run).
  std::vector<std::string> record_args;  // empty with --record none
  std::vector<std::string> controller_args;
  std::vector<std::string> sim_args;
  std::string weights_copied_to;  // after the run (the end of a training cycle); else empty
};

struct ConfigFile {
  bool baselines = true;     // --no-baselines not given
  std::string record;        // --record: all | none
  int hang_s = 0;            // --hang-s
  std::vector<int> domains;  // one per job; the manifest has the first
  std::string bin_dir;       // where bcnav-sim, bcnav-controller and bcnav-record were run from
  std::string cwd_of_runs;   // the experiment folder, absolute: the children's working directory
  // --generated-train-worlds / --add-generated-train-worlds: count, seed, mode, folder and the
  // files (count 0: none; the manifest's train_worlds lists the files too).
  GeneratedTrainWorlds generated_train_worlds;
  std::vector<RunCommands> runs;
};

ConfigFile make_config_file(const Config& c, const std::vector<PlannedRun>& runs,
                            const std::vector<int>& domains, int hang_s, const std::string& out_dir,
                            const std::string& bin_dir);
// Throws std::runtime_error naming the file when it cannot be written.
void write_config_file(const ConfigFile& c, const std::string& path);

}  // namespace bcnav::tools::experiment
