// Random training worlds from a seed (`bcnav-world generate`, `bcnav-experiment
// --generated-train-worlds`): the CNN has to generalise to worlds and textures it never saw,
// and five hand-made training worlds are too few for that.
//
// A seed gives one world, the same bytes on every platform (integer draws, docs/world-format.md
// "Generated worlds"): a layout (rooms, L/T/U shapes, corridors, partitions, halls with pillars
// and crates), textures of every procedural kind in colours from the whole colour space, lights
// and spawn poses. Every candidate is loaded with the real loader and checked against the rules
// of the built-in worlds (surfaces touch or leave 2 m, spawns keep 0.9 m clear, the free floor
// is one connected piece); a refused candidate is drawn again from the next sub-seed.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "sim_backend/world/world.hpp"

namespace bcnav::sim {

enum class LayoutKind {
  kRoom,        // a rectangular room, 6-16 m sides, some corners cut at 45 degrees
  kLShape,      // L-shaped room
  kTShape,      // T-shaped room
  kUShape,      // U-shaped room
  kCorridors,   // corridors around blocks, with junctions, dead ends and small plazas
  kPartitions,  // a room with free-standing and wall-attached partitions
  kHall,        // a hall with pillars and crates
};

inline constexpr int kLayoutKindCount = 7;

const char* to_string(LayoutKind kind);  // "room", "l_shape", ...
// The kind named `name` (as to_string writes it); false if unknown.
bool layout_kind_from_string(std::string_view name, LayoutKind& kind);

struct GeneratorConfig {
  std::vector<LayoutKind> layouts;  // the kinds to draw from; empty: all of them
  // Colours a generated texture must not come near (within `avoid_color_tolerance` in every
  // channel), e.g. those of the test worlds, so that their textures stay novel.
  std::vector<cv::Vec3b> avoid_colors;
  int avoid_color_tolerance = 12;
  int max_attempts = 40;  // candidates drawn before giving up
};

struct GeneratedWorld {
  std::string yaml;  // the world file's text
  World world;       // as the loader read it back
  LayoutKind layout = LayoutKind::kRoom;
  int attempts = 1;  // candidates drawn, the accepted one included
};

// The world of `seed`, named `name` (letters, digits, '_', '-', '.'), role train. Throws
// std::invalid_argument for a bad name or config, std::runtime_error naming the seed and the
// last refusal when no candidate passes within config.max_attempts.
GeneratedWorld generate_world(const GeneratorConfig& config, std::uint64_t seed,
                              const std::string& name);

// generate_world(...).yaml.
std::string generate_world_yaml(const GeneratorConfig& config, std::uint64_t seed,
                                std::string name);

// The seed of world `index` of a set generated from `set_seed`, and its name
// ("<prefix>_<set_seed>_<index>").
std::uint64_t generated_world_seed(std::uint64_t set_seed, int index);
std::string generated_world_name(const std::string& prefix, std::uint64_t set_seed, int index);

// The colours of every texture of the given worlds, to avoid (GeneratorConfig::avoid_colors).
std::vector<cv::Vec3b> texture_colors(const std::vector<World>& worlds);

}  // namespace bcnav::sim
