// Small worlds built in code for the sensor tests, with solid-colour textures made here (not by
// the procedural generator), so the expected pixel colours are known exactly.
#pragma once

#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <span>
#include <string>

#include "sim_backend/world/world.hpp"

namespace bcnav::sim::test {

inline Texture solid_texture(const std::string& name, const cv::Vec3b& rgb, double tile_m = 1.0) {
  TextureSpec spec;
  spec.name = name;
  spec.kind = TextureKind::kSolid;
  spec.colors = {rgb};
  spec.tile_m = tile_m;
  return Texture(spec, cv::Mat3b(4, 4, rgb));
}

// Two-colour checkerboard of `cells` x `cells` squares per tile.
inline Texture checker_texture(const std::string& name, const cv::Vec3b& a, const cv::Vec3b& b,
                               double tile_m, int cells = 2, int px_per_cell = 8) {
  TextureSpec spec;
  spec.name = name;
  spec.kind = TextureKind::kCheckers;
  spec.colors = {a, b};
  spec.tile_m = tile_m;
  const int n = cells * px_per_cell;
  cv::Mat3b tile(n, n);
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      tile(r, c) = ((r / px_per_cell + c / px_per_cell) % 2 == 0) ? a : b;
    }
  }
  return Texture(spec, tile);
}

inline const cv::Vec3b kRed{200, 30, 30};
inline const cv::Vec3b kGreen{30, 160, 40};
inline const cv::Vec3b kBlue{40, 60, 210};
inline const cv::Vec3b kYellow{220, 200, 20};
inline const cv::Vec3b kGrey{128, 128, 128};

// A world with the textures 0 red (walls), 1 green (floor), 2 blue (ceiling), 3 yellow
// (obstacles), 4 grey; ambient light 1 and no point lights, so every pixel shows its texture's
// colour exactly.
inline World empty_world(double ceiling_height = 2.5) {
  World w;
  w.name = "sensor_test";
  w.textures = {solid_texture("red", kRed), solid_texture("green", kGreen),
                solid_texture("blue", kBlue), solid_texture("yellow", kYellow),
                solid_texture("grey", kGrey)};
  w.floor_texture = 1;
  w.ceiling_texture = 2;
  w.ceiling_height = ceiling_height;
  w.lighting.ambient = Eigen::Vector3d(1.0, 1.0, 1.0);
  w.spawns.push_back(Pose2{});
  return w;
}

inline void add_wall(World& w, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                     double height = 2.5, TextureId tex = 0) {
  Wall wall;
  wall.a = a;
  wall.b = b;
  wall.height = height;
  wall.texture = tex;
  w.walls.push_back(wall);
}

// Axis-aligned square room of side `side` centred at the origin.
inline World square_room(double side, double wall_height = 2.5) {
  World w = empty_world(wall_height);
  const double h = 0.5 * side;
  add_wall(w, {-h, -h}, {h, -h}, wall_height);
  add_wall(w, {h, -h}, {h, h}, wall_height);
  add_wall(w, {h, h}, {-h, h}, wall_height);
  add_wall(w, {-h, h}, {-h, -h}, wall_height);
  return w;
}

inline void add_box(World& w, const Eigen::Vector2d& center, const Eigen::Vector2d& size,
                    double height, double yaw = 0.0, TextureId tex = 3) {
  Box b;
  b.center = center;
  b.size = size;
  b.height = height;
  b.yaw = yaw;
  b.texture = tex;
  w.boxes.push_back(b);
}

inline void add_cylinder(World& w, const Eigen::Vector2d& center, double radius, double height,
                         TextureId tex = 3) {
  Cylinder c;
  c.center = center;
  c.radius = radius;
  c.height = height;
  c.texture = tex;
  w.cylinders.push_back(c);
}

// FNV-1a 64-bit hash of an image.
inline std::uint64_t image_hash(std::span<const std::uint8_t> bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::uint8_t b : bytes) {
    h ^= b;
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace bcnav::sim::test
