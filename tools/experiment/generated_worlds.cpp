// Generated training worlds for the experiment (generated_worlds.hpp).
#include "tools/experiment/generated_worlds.hpp"

#include <stdexcept>

#include "sim_backend/world/generated_world_files.hpp"
#include "sim_backend/world/world_loader.hpp"

namespace bcnav::tools::experiment {

std::vector<std::string> generate_train_worlds(Config& c) {
  GeneratedTrainWorlds& g = c.generated;
  if (g.mode != "replace" && g.mode != "add") {
    throw std::invalid_argument(
        "generated training worlds: mode must be 'replace' or 'add', got '" + g.mode + "'");
  }
  if (g.count < 1) {
    throw std::invalid_argument("generated training worlds: count must be at least 1, got " +
                                std::to_string(g.count));
  }
  std::vector<sim::World> tests;
  for (const std::string& w : c.test_worlds) {
    try {
      tests.push_back(sim::load_world(w));
    } catch (const std::exception&) {
      // bcnav-sim refuses it when its run starts and says why; nothing to avoid here.
    }
  }
  sim::GeneratorConfig config;
  config.avoid_colors = sim::texture_colors(tests);
  const auto files = sim::write_generated_worlds(config, g.seed, g.count, g.dir, "gen");
  g.files.clear();
  std::vector<std::string> lines;
  for (const sim::GeneratedWorldFile& f : files) {
    g.files.push_back(f.path);
    lines.push_back(sim::describe(f));
  }
  if (g.mode == "replace") c.train_worlds.clear();
  c.train_worlds.insert(c.train_worlds.end(), g.files.begin(), g.files.end());
  return lines;
}

}  // namespace bcnav::tools::experiment
