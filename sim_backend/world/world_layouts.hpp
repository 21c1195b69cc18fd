// The world generator's floor plans: rooms, L/T/U shapes, corridors, partitions, halls, drawn
// from a GeneratorRng on a centimetre grid (integers, so a plan is the same everywhere).
//
// A plan keeps the built-in worlds' rule by construction: any two surfaces either touch or
// leave more than 2 m. world_generator.cpp turns a plan into a world file (textures, lights,
// spawns) and checks the loaded result again.
#pragma once

#include <vector>

#include "sim_backend/world/generator_rng.hpp"
#include "sim_backend/world/world_generator.hpp"

namespace bcnav::sim::worldgen {

struct Point {
  int x = 0;  // centimetres
  int y = 0;
};

// One wall; `group` is the outline or partition it belongs to (0: the room's own outline).
struct WallPiece {
  Point a;
  Point b;
  int group = 0;
};

struct Pillar {
  Point center;
  int radius_cm = 30;
  bool full_height = true;  // else a drum of height_cm
  int height_cm = 100;
};

struct Crate {
  Point center;
  int size_x_cm = 60;
  int size_y_cm = 60;
  int yaw_deg = 0;
  int height_cm = 80;
};

struct Layout {
  LayoutKind kind = LayoutKind::kRoom;
  std::vector<Point> room;                // closed outline of the floor
  std::vector<std::vector<Point>> holes;  // closed outlines of solid blocks inside it
  std::vector<WallPiece> walls;
  int groups = 1;      // wall groups: 0 the room's outline, then blocks and partitions
  int partitions = 0;  // free-standing or wall-attached partitions among the groups
  std::vector<Pillar> pillars;
  std::vector<Crate> crates;
};

// A plan of `kind`. Always returns a closed plan; it may have fewer obstacles than drawn when
// they did not fit.
Layout make_layout(LayoutKind kind, GeneratorRng& rng);

// True when (x, y) (metres) is floor: inside the room and outside every block.
bool on_floor(const Layout& layout, double x_m, double y_m);

// Distance in metres from (x, y) to the nearest wall, pillar or crate; a crate counts as the
// disk around its corners, so the value never exceeds the true clearance.
double clearance_m(const Layout& layout, double x_m, double y_m);

}  // namespace bcnav::sim::worldgen
