// Writing a set of generated worlds to a folder (generated_world_files.hpp).
#include "sim_backend/world/generated_world_files.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace bcnav::sim {

std::vector<GeneratedWorldFile> write_generated_worlds(const GeneratorConfig& config,
                                                       std::uint64_t set_seed, int count,
                                                       const std::string& dir,
                                                       const std::string& prefix) {
  namespace fs = std::filesystem;
  if (count < 0) {
    throw std::invalid_argument("generated worlds: count must not be negative, got " +
                                std::to_string(count));
  }
  if (prefix.empty() || prefix.find('/') != std::string::npos) {
    throw std::invalid_argument("generated worlds: bad prefix '" + prefix + "'");
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw std::runtime_error("generated worlds: cannot create the folder '" + dir +
                             "': " + (ec ? ec.message() : "not a folder"));
  }
  std::vector<GeneratedWorldFile> files;
  for (int i = 0; i < count; ++i) {
    const std::string name = generated_world_name(prefix, set_seed, i);
    const GeneratedWorld g = generate_world(config, generated_world_seed(set_seed, i), name);
    const std::string path = (fs::path(dir) / (name + ".yaml")).string();
    {
      std::ofstream out(path, std::ios::binary | std::ios::trunc);
      out << g.yaml;
      out.close();
      if (!out) throw std::runtime_error("generated worlds: cannot write '" + path + "'");
    }
    GeneratedWorldFile f;
    f.path = path;
    f.name = name;
    f.layout = g.layout;
    const Eigen::Vector4d b = g.world.bounds();
    f.width_m = b[2] - b[0];
    f.depth_m = b[3] - b[1];
    f.walls = g.world.walls.size();
    f.boxes = g.world.boxes.size();
    f.cylinders = g.world.cylinders.size();
    f.spawns = g.world.spawns.size();
    f.textures = g.world.textures.size();
    f.lights = g.world.lighting.lights.size();
    f.attempts = g.attempts;
    files.push_back(std::move(f));
  }
  return files;
}

std::string describe(const GeneratedWorldFile& f) {
  char line[256];
  std::snprintf(line, sizeof line,
                "%-16s %-10s %5.1f x %4.1f m  walls %2zu  boxes %zu  cylinders %zu  spawns %zu  "
                "textures %2zu  lights %zu",
                f.name.c_str(), to_string(f.layout), f.width_m, f.depth_m, f.walls, f.boxes,
                f.cylinders, f.spawns, f.textures, f.lights);
  return line;
}

}  // namespace bcnav::sim
