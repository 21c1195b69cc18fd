// A top-down picture of a world: floor, walls, obstacles, spawn poses, and optionally a path.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "sim_backend/world/world.hpp"

namespace bcnav::sim {

struct MapStyle {
  double pixels_per_m = 50.0;
  int margin_px = 20;
  bool draw_grid = true;    // 1 m grid
  bool draw_spawns = true;  // arrows at the spawn poses
  bool draw_legend = true;  // world name and scale bar
};

// BGR image ready for cv::imwrite. World +y (North) is up in the image. Throws
// std::invalid_argument when the map would have more than 8192 pixels on a side.
cv::Mat3b render_top_down_map(const World& world, const MapStyle& style = {},
                              const std::vector<Pose2>& path = {});

// World to pixel transform of the map produced with `style` for `world`.
cv::Point2d map_pixel(const World& world, const MapStyle& style, double x, double y);

}  // namespace bcnav::sim
