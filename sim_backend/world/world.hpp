// The world model: what a world file describes, after loading and validation.
//
// Everything is a vertical prism standing on the floor (z = 0): walls are zero-thickness
// vertical quads over a segment, boxes and cylinders are solid. The laser, the camera and the
// physics all read this one description, so what the robot sees is what it bumps into.
// World frame: +x East, +y North, z up, metres; yaw counter-clockwise from +x, radians.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "sim_backend/world/texture.hpp"

namespace bcnav::sim {

struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

// Index into World::textures.
using TextureId = std::uint32_t;

// Where a world element came from, so errors found after loading still point at the file.
struct SourceRef {
  int line = 0;  // 1-based line in the world file, 0 when generated
};

struct Wall {
  Eigen::Vector2d a;
  Eigen::Vector2d b;
  double height = 2.5;
  TextureId texture = 0;
  SourceRef source;
};

struct Box {
  Eigen::Vector2d center;
  Eigen::Vector2d size;  // full extent along the box's own x and y
  double yaw = 0.0;
  double height = 1.0;
  TextureId texture = 0;
  SourceRef source;
};

struct Cylinder {
  Eigen::Vector2d center;
  double radius = 0.2;
  double height = 1.0;
  TextureId texture = 0;
  SourceRef source;
};

struct PointLight {
  Eigen::Vector3d position;
  Eigen::Vector3d color{1.0, 1.0, 1.0};  // linear RGB multiplier
  double intensity = 1.0;                // irradiance scale at 1 m
};

struct Lighting {
  Eigen::Vector3d ambient{0.35, 0.35, 0.35};
  std::vector<PointLight> lights;
};

struct World {
  std::string name;
  std::string source_path;  // file it was loaded from ("" for built-in/generated)
  int format_version = 1;
  std::string description;
  bool test_world = false;  // a test environment: its textures appear in no training world

  std::vector<Texture> textures;
  std::vector<Wall> walls;  // polygons are expanded into their edges at load time
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;

  TextureId floor_texture = 0;
  TextureId ceiling_texture = 0;
  double ceiling_height = 2.5;
  Lighting lighting;
  std::vector<Pose2> spawns;   // at least one
  double robot_radius = 0.25;  // radius of the robot disk the spawns were checked against

  // Axis-aligned bounds of all geometry: min x, min y, max x, max y.
  Eigen::Vector4d bounds() const;
};

// Every surface the robot can touch or the laser can hit gets one id, in this order:
// walls, then boxes, then cylinders. Contacts and the map legend use these ids.
struct SurfaceIds {
  static std::uint32_t wall(std::size_t i) { return static_cast<std::uint32_t>(i); }
  static std::uint32_t box(const World& w, std::size_t i) {
    return static_cast<std::uint32_t>(w.walls.size() + i);
  }
  static std::uint32_t cylinder(const World& w, std::size_t i) {
    return static_cast<std::uint32_t>(w.walls.size() + w.boxes.size() + i);
  }
};

}  // namespace bcnav::sim
