#include "tools/experiment/config.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace bcnav::tools::experiment {

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(RunCommands, id, controller_seed, sim_seed, record_args,
                                   controller_args, sim_args, weights_copied_to)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(GeneratedTrainWorlds, count, seed, mode, dir, files)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ConfigFile, baselines, record, hang_s, domains, bin_dir,
                                   cwd_of_runs, generated_train_worlds, runs)

ConfigFile make_config_file(const Config& c, const std::vector<PlannedRun>& runs,
                            const std::vector<int>& domains, int hang_s, const std::string& out_dir,
                            const std::string& bin_dir) {
  ConfigFile f;
  f.baselines = c.baselines;
  f.record = c.record ? "all" : "none";
  f.hang_s = hang_s;
  f.domains = domains;
  f.bin_dir = bin_dir;
  f.cwd_of_runs = out_dir;
  f.generated_train_worlds = c.generated;
  for (const PlannedRun& r : runs) {
    f.runs.push_back({r.entry.id, r.controller_seed, r.sim_seed, r.record_args, r.controller_args,
                      r.sim_args, r.copy_weights_to});
  }
  return f;
}

void write_config_file(const ConfigFile& c, const std::string& path) {
  // Written once, before the first run: nothing reads it while the experiment runs.
  std::ofstream out(path);
  out << nlohmann::json(c).dump(2) << "\n";
  if (!out) throw std::runtime_error("cannot write " + path);
}

}  // namespace bcnav::tools::experiment
