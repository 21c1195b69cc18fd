#include "tools/report/figures/map_panel.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "tools/report/plot/canvas.hpp"
#include "tools/report/plot/colormap.hpp"

namespace bcnav::tools::report::figures {

MapCanvas::MapCanvas(const sim::World& world, int target_px) : world_(world) {
  const auto b = world.bounds();
  const double span = std::max({b[2] - b[0], b[3] - b[1], 0.5});
  style_.pixels_per_m = target_px / span;
  style_.margin_px = 8;
  style_.draw_spawns = false;  // the trajectory is the subject; spawn arrows hide its start
  style_.draw_legend = false;  // our own title and scale (the grid is 1 m) instead
  base_ = sim::render_top_down_map(world, style_);
  origin_ = sim::map_pixel(world, style_, 0, 0);
  const cv::Point2d ex = sim::map_pixel(world, style_, 1, 0) - origin_;
  const cv::Point2d ey = sim::map_pixel(world, style_, 0, 1) - origin_;
  scale_ = {ex.x, ey.y};
}

cv::Point MapCanvas::to_px(double x, double y) const {
  const cv::Point2d p = sim::map_pixel(world_, style_, x, y);
  return {cvRound(p.x), cvRound(p.y)};
}

cv::Point2d MapCanvas::to_world(int u, int v) const {
  return {(u - origin_.x) / scale_.x, (v - origin_.y) / scale_.y};
}

cv::Mat3b MapCanvas::panel(const std::vector<MapPoint>& points, double lo, double hi,
                           const std::string& title, const std::string& bar_label,
                           const cv::Mat3b* background) const {
  cv::Mat3b map = (background != nullptr ? *background : base_).clone();
  for (const auto& p : points) {
    cv::circle(map, to_px(p.x_m, p.y_m), 3, cv::Scalar(plot::viridis(p.value, lo, hi)), cv::FILLED,
               cv::LINE_AA);
  }
  const int bar_w = bar_label.empty() ? 0 : 84;
  const int title_h = 26;
  cv::Mat3b out = plot::blank(map.cols + bar_w, map.rows + title_h);
  map.copyTo(out(cv::Rect(0, title_h, map.cols, map.rows)));
  plot::text(out, title, {map.cols / 2, 18}, plot::Align::kCentre, {0.45, 1, plot::kBlack});
  if (bar_w > 0) {
    plot::colour_bar(out, {map.cols + 8, title_h, bar_w - 8, map.rows}, lo, hi, bar_label);
  }
  return out;
}

}  // namespace bcnav::tools::report::figures
