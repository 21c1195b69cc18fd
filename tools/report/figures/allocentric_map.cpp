#include <array>
#include <cmath>

#include "tools/analysis/allocentric.hpp"
#include "tools/report/figures/figures.hpp"
#include "tools/report/figures/map_panel.hpp"
#include "tools/report/plot/canvas.hpp"

namespace bcnav::tools::report::figures {

namespace {

// The figure's columns, in the paper's order; which cell looks where is the analysis library's
// rule (analysis/allocentric.hpp), so the figure shows what the results measure.
struct Column {
  analysis::Compass direction;
  const char* name;
};
constexpr std::array<Column, 4> kColumns{{{analysis::Compass::kNorth, "North"},
                                          {analysis::Compass::kSouth, "South"},
                                          {analysis::Compass::kEast, "East"},
                                          {analysis::Compass::kWest, "West"}}};

}  // namespace

cv::Mat3b allocentric(const sim::World& world, const analysis::Track& track,
                      const std::string& title) {
  const MapCanvas canvas(world, 300);
  std::vector<cv::Mat3b> rows;
  for (const bool predicted : {true, false}) {
    std::vector<cv::Mat3b> panels;
    for (std::size_t c = 0; c < kColumns.size(); ++c) {
      const double phi = analysis::compass_angle_rad(kColumns[c].direction);
      std::vector<MapPoint> pts;
      pts.reserve(track.frames.size());
      for (const auto& f : track.frames) {
        const auto& v = predicted ? f.predicted : f.target;
        const int cell = analysis::egocentric_cell_for_direction(phi, f.yaw_rad, f.count);
        pts.push_back({f.x_m, f.y_m, cell < 0 ? NAN : v[static_cast<std::size_t>(cell)]});
      }
      // One colour bar per row, at its end: the scale is the same 0..1 in every panel.
      const bool last = c + 1 == kColumns.size();
      panels.push_back(canvas.panel(
          pts, 0.0, 1.0, std::string(predicted ? "predicted " : "target ") + kColumns[c].name,
          last ? "activation" : ""));
    }
    rows.push_back(plot::hstack(panels, 8));
  }
  return plot::with_title(plot::vstack(rows, 12), title,
                          "top: CNN prediction, bottom: laser label; each point is a camera frame "
                          "at the robot's position, North up");
}

}  // namespace bcnav::tools::report::figures
