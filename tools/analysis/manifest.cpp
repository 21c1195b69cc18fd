#include "tools/analysis/manifest.hpp"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "tools/analysis/json_file.hpp"

namespace bcnav::tools::analysis {

using nlohmann::json;

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(RunEntry, id, variant, cells, policy, infer, seed,
                                                phase, cycle, mode, world, world_path, spawn,
                                                episode, duration_s, dir, recording, event_log,
                                                controller_stats, sim_stats, weights_in,
                                                weights_out, status, error, startup_failures,
                                                wall_s)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(Manifest, protocol, segment_s, cycles,
                                                test_episode_s, test_episodes_per_world,
                                                train_worlds, test_worlds, variants, seeds, infer,
                                                policy, domain, command, started_utc, bcnav_version,
                                                bcnav_revision, fastdds_version, opencv_version,
                                                simbody_version, runs)

void write_manifest(const Manifest& m, const std::string& path) {
  // Written next to the target and renamed over it: a reader (or a crash) never sees half.
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error("cannot write " + tmp);
    out << json(m).dump(2) << "\n";
    if (!out) throw std::runtime_error("cannot write " + tmp);
  }
  std::filesystem::rename(tmp, path);
}

Manifest read_manifest(const std::string& path) {
  return read_json_file<Manifest>(path, "experiment manifest");
}

}  // namespace bcnav::tools::analysis
