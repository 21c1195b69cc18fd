// A trajectory panel: the world's top-down map (sim_backend's renderer) with points coloured by
// a value, a title above and a colour bar beside it. Every map figure is built from these.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sim_backend/world/top_down_map.hpp"

namespace bcnav::tools::report::figures {

struct MapPoint {
  double x_m, y_m, value;
};

class MapCanvas {
 public:
  // Scaled so the larger side of the world is about `target_px` wide.
  MapCanvas(const sim::World& world, int target_px);

  const sim::World& world() const { return world_; }
  const sim::MapStyle& style() const { return style_; }
  const cv::Mat3b& base() const { return base_; }
  cv::Point to_px(double x, double y) const;
  // World coordinates of a pixel of base(): the inverse of map_pixel (an axis-aligned scale).
  cv::Point2d to_world(int u, int v) const;

  // The map with `points` over it (in order, so later points lie on top), `title` above and,
  // when `bar_label` is not empty, a colour bar for [lo, hi] at the right.
  cv::Mat3b panel(const std::vector<MapPoint>& points, double lo, double hi,
                  const std::string& title, const std::string& bar_label,
                  const cv::Mat3b* background = nullptr) const;

 private:
  const sim::World& world_;
  sim::MapStyle style_;
  cv::Mat3b base_;
  cv::Point2d origin_, scale_;
};

}  // namespace bcnav::tools::report::figures
