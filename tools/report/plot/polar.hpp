// The egocentric polar plot of a frame's cells: cell t of d drawn at t*360/d degrees
// counter-clockwise from straight ahead, ahead pointing up (the robot's view from above), its
// activation in [0, 1] as the radius. Curves are closed polygons through the cells.
#pragma once

#include <opencv2/core.hpp>
#include <span>
#include <string>
#include <vector>

#include "tools/report/plot/axes.hpp"

namespace bcnav::tools::report::plot {

// Pixel of cell t of d at radius `value` (0..1 of `radius_px`) around `centre`.
cv::Point2d polar_point(cv::Point2d centre, double radius_px, int t, int d, double value);

struct PolarCurve {
  std::vector<float> values;  // one per cell, in [0, 1]
  cv::Scalar colour;
  std::string label;
};

// A square panel of `size` pixels: rings at 0.25..1, spokes at the cells, the curves, a legend
// and `title` above.
cv::Mat3b polar_plot(int size, int cells, const std::vector<PolarCurve>& curves,
                     const std::string& title);

}  // namespace bcnav::tools::report::plot
