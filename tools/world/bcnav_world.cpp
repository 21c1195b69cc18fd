// bcnav-world: a way to see a world.
//
//   bcnav-world list                          built-in worlds, their role and size
//   bcnav-world check FILE|NAME...            load each, print OK or "file:line: reason"
//   bcnav-world map WORLD -o map.png          top-down map (walls, obstacles, spawn poses)
//   bcnav-world view WORLD -o cam.png         the robot camera's view from a spawn or a pose
//   bcnav-world generate --seed S --count N --out DIR [--prefix gen]
//                                             random training worlds DIR/gen_S_<i>.yaml
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "sim_backend/sensors/camera.hpp"
#include "sim_backend/world/generated_world_files.hpp"
#include "sim_backend/world/outline.hpp"
#include "sim_backend/world/top_down_map.hpp"
#include "sim_backend/world/world_loader.hpp"

namespace {

using namespace bcnav::sim;

constexpr double kDegToRad = std::numbers::pi / 180.0;

void write_png(const std::string& path, const cv::Mat& bgr) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, bgr);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("cannot write '" + path + "': " + e.what());
  }
  if (!ok) {
    throw std::runtime_error("cannot write '" + path + "'");
  }
}

int cmd_list() {
  const std::vector<std::string> names = builtin_world_names();
  if (names.empty()) {
    std::fprintf(stderr, "no built-in worlds in '%s'\n", worlds_dir().c_str());
    return 1;
  }
  std::printf("%-24s %-6s %-13s %6s %6s %6s  %s\n", "name", "role", "size (m)", "walls", "boxes",
              "cyls", "description");
  int failures = 0;
  for (const std::string& name : names) {
    try {
      const World w = load_world(name);
      const Eigen::Vector4d b = w.bounds();
      char size[32];
      std::snprintf(size, sizeof size, "%.1f x %.1f", b[2] - b[0], b[3] - b[1]);
      std::printf("%-24s %-6s %-13s %6zu %6zu %6zu  %s\n", name.c_str(),
                  w.test_world ? "test" : "train", size, w.walls.size(), w.boxes.size(),
                  w.cylinders.size(), w.description.c_str());
    } catch (const std::exception& e) {
      std::printf("%-24s ERROR  %s\n", name.c_str(), e.what());
      ++failures;
    }
  }
  return failures == 0 ? 0 : 1;
}

int cmd_check(const std::vector<std::string>& worlds) {
  int failures = 0;
  for (const std::string& name : worlds) {
    try {
      const World w = load_world(name);
      std::printf("%s: OK (%zu walls, %zu boxes, %zu cylinders, %zu spawns)\n",
                  w.source_path.empty() ? name.c_str() : w.source_path.c_str(), w.walls.size(),
                  w.boxes.size(), w.cylinders.size(), w.spawns.size());
    } catch (const WorldError& e) {
      std::printf("%s\n", e.what());
      ++failures;
    } catch (const std::exception& e) {
      std::printf("%s: %s\n", name.c_str(), e.what());
      ++failures;
    }
  }
  return failures == 0 ? 0 : 1;
}

int cmd_map(const std::string& world_name, const std::string& out, double ppm) {
  const World w = load_world(world_name);
  MapStyle style;
  style.pixels_per_m = ppm;
  write_png(out, render_top_down_map(w, style));
  std::printf("wrote %s\n", out.c_str());
  return 0;
}

struct GenerateOptions {
  std::uint64_t seed = 1;
  int count = 1;
  std::string out;
  std::string prefix = "gen";
  std::vector<std::string> layouts;
};

// The generated worlds keep away from the built-in test worlds' colours, so that those stay
// novel to a network trained on generated worlds.
int cmd_generate(const GenerateOptions& o) {
  GeneratorConfig config;
  for (const std::string& l : o.layouts) {
    LayoutKind kind;
    if (!layout_kind_from_string(l, kind)) {
      std::string known;
      for (int k = 0; k < kLayoutKindCount; ++k) {
        known += std::string(k ? ", " : "") + to_string(static_cast<LayoutKind>(k));
      }
      throw CLI::ValidationError("--layouts", "unknown layout '" + l + "' (known: " + known + ")");
    }
    config.layouts.push_back(kind);
  }
  std::vector<World> test_worlds;
  for (const std::string& name : builtin_world_names()) {
    World w = load_world(name);
    if (w.test_world) test_worlds.push_back(std::move(w));
  }
  config.avoid_colors = texture_colors(test_worlds);
  for (const GeneratedWorldFile& f :
       write_generated_worlds(config, o.seed, o.count, o.out, o.prefix)) {
    std::printf("%s  -> %s\n", describe(f).c_str(), f.path.c_str());
  }
  return 0;
}

Pose2 parse_pose(const std::string& text) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    double x = 0.0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(x)) {
      throw CLI::ValidationError("--pose", "expected x,y,yaw_deg, got '" + text + "'");
    }
    v.push_back(x);
  }
  if (v.size() != 3) {
    throw CLI::ValidationError("--pose", "expected x,y,yaw_deg, got '" + text + "'");
  }
  return {v[0], v[1], v[2] * kDegToRad};
}

struct ViewOptions {
  std::string world;
  std::string out = "cam.png";
  int spawn = 0;
  std::string pose;
  int width = 256;
  int height = 256;
  double hfov_deg = 0.977 / kDegToRad;
  double noise = 0.0;
  unsigned seed = 1;
};

int cmd_view(const ViewOptions& o) {
  const World w = load_world(o.world);
  Pose2 pose;
  if (!o.pose.empty()) {
    pose = parse_pose(o.pose);
  } else {
    if (o.spawn < 0 || static_cast<std::size_t>(o.spawn) >= w.spawns.size()) {
      throw CLI::ValidationError("--spawn",
                                 "world '" + w.name + "' has " + std::to_string(w.spawns.size()) +
                                     " spawn poses, no index " + std::to_string(o.spawn));
    }
    pose = w.spawns[static_cast<std::size_t>(o.spawn)];
  }
  const Outline outline = make_outline(w);
  CameraConfig cfg;
  cfg.width = o.width;
  cfg.height = o.height;
  cfg.hfov_rad = o.hfov_deg * kDegToRad;
  cfg.noise_std = o.noise;
  cfg.seed = o.seed;
  Camera cam(w, outline, cfg);
  cv::Mat3b rgb(cfg.height, cfg.width);
  cam.render(pose, std::span<std::uint8_t>(rgb.data, cam.bytes()));
  cv::Mat3b bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  write_png(o.out, bgr);
  std::printf("wrote %s (%dx%d, pose x=%.3f y=%.3f yaw=%.1f deg)\n", o.out.c_str(), cfg.width,
              cfg.height, pose.x, pose.y, pose.yaw / kDegToRad);
  return 0;
}

int run(int argc, char** argv) {
  CLI::App app{"bcnav-world: list, check and look at the simulation's worlds"};
  app.require_subcommand(1);

  CLI::App* list = app.add_subcommand("list", "built-in worlds with their role and size");

  std::vector<std::string> check_worlds;
  CLI::App* check = app.add_subcommand(
      "check", "load world files or built-in names; print OK or 'file:line: reason'");
  check->add_option("worlds", check_worlds, "world files or built-in world names")->required();

  std::string map_world;
  std::string map_out = "map.png";
  double ppm = 50.0;
  CLI::App* map = app.add_subcommand("map", "render a top-down map of a world to PNG");
  map->add_option("world", map_world, "world file or built-in name")->required();
  map->add_option("-o,--output", map_out, "PNG file to write")->capture_default_str();
  map->add_option("--ppm", ppm, "pixels per metre")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();

  ViewOptions view_opt;
  CLI::App* view = app.add_subcommand("view", "render the robot camera's view to PNG");
  view->add_option("world", view_opt.world, "world file or built-in name")->required();
  view->add_option("-o,--output", view_opt.out, "PNG file to write")->capture_default_str();
  auto* spawn_opt =
      view->add_option("--spawn", view_opt.spawn, "index of the spawn pose")->capture_default_str();
  auto* pose_opt =
      view->add_option("--pose", view_opt.pose, "robot pose x,y,yaw_deg (metres, degrees)");
  spawn_opt->excludes(pose_opt);
  view->add_option("--width", view_opt.width, "image width")
      ->check(CLI::Range(1, 8192))
      ->capture_default_str();
  view->add_option("--height", view_opt.height, "image height")
      ->check(CLI::Range(1, 8192))
      ->capture_default_str();
  view->add_option("--hfov-deg", view_opt.hfov_deg, "horizontal field of view, degrees")
      ->check(CLI::Range(1.0, 170.0))
      ->capture_default_str();
  view->add_option("--noise", view_opt.noise, "Gaussian pixel noise std, 8-bit units")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  view->add_option("--seed", view_opt.seed, "noise seed")->capture_default_str();

  GenerateOptions gen_opt;
  CLI::App* generate = app.add_subcommand(
      "generate", "write random training worlds DIR/<prefix>_<seed>_<i>.yaml from a seed");
  generate->add_option("--seed", gen_opt.seed, "seed of the set of worlds")->required();
  generate->add_option("--count", gen_opt.count, "number of worlds")
      ->check(CLI::Range(1, 100000))
      ->required();
  generate->add_option("--out", gen_opt.out, "folder to write them to (created)")->required();
  generate->add_option("--prefix", gen_opt.prefix, "file and world name prefix")
      ->capture_default_str();
  generate
      ->add_option("--layouts", gen_opt.layouts,
                   "draw only these layouts, comma list: room, l_shape, t_shape, u_shape, "
                   "corridors, partitions, hall (default: all)")
      ->delimiter(',');

  CLI11_PARSE(app, argc, argv);

  try {
    if (list->parsed()) {
      return cmd_list();
    }
    if (check->parsed()) {
      return cmd_check(check_worlds);
    }
    if (map->parsed()) {
      return cmd_map(map_world, map_out, ppm);
    }
    if (view->parsed()) {
      return cmd_view(view_opt);
    }
    if (generate->parsed()) {
      return cmd_generate(gen_opt);
    }
  } catch (const CLI::Error& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bcnav-world: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bcnav-world: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "bcnav-world: unknown error\n");
  }
  return 1;
}
