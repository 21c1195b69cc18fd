// A set of generated worlds written to a folder, as `bcnav-world generate` and
// `bcnav-experiment --generated-train-worlds` both make it: DIR/<prefix>_<seed>_<i>.yaml.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "sim_backend/world/world_generator.hpp"

namespace bcnav::sim {

// What was written, for the one line per world the tools print.
struct GeneratedWorldFile {
  std::string path;
  std::string name;
  LayoutKind layout = LayoutKind::kRoom;
  double width_m = 0.0;
  double depth_m = 0.0;
  std::size_t walls = 0, boxes = 0, cylinders = 0, spawns = 0, textures = 0, lights = 0;
  int attempts = 1;
};

// Writes worlds 0..count-1 of the set `set_seed` (world i from generated_world_seed(set_seed,
// i)) into `dir`, which is created; an existing file of the same name is replaced. Throws
// std::invalid_argument for a bad count or prefix, std::runtime_error naming the file that
// cannot be written or the seed that gives no world.
std::vector<GeneratedWorldFile> write_generated_worlds(const GeneratorConfig& config,
                                                       std::uint64_t set_seed, int count,
                                                       const std::string& dir,
                                                       const std::string& prefix = "gen");

// "gen_1_0  hall  12.3 x 9.8 m  walls 4  boxes 3  cylinders 5  spawns 6  textures 9  lights 2"
std::string describe(const GeneratedWorldFile& file);

}  // namespace bcnav::sim
