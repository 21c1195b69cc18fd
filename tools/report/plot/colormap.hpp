// Colour for a value: viridis (perceptually uniform, readable in grey and by colour-blind
// readers) sampled from its published anchor colours, plus the colour bar that explains it.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace bcnav::tools::report::plot {

// BGR colour of u in [0, 1] (clamped; NaN reads as 0). viridis: 0 dark purple, 1 yellow.
cv::Vec3b viridis(double u);
// The same for v in [lo, hi].
cv::Vec3b viridis(double v, double lo, double hi);

// A vertical colour bar in `area` of `img` (bar on the left, tick labels right of it), lo at
// the bottom, `label` written vertically beside the ticks.
void colour_bar(cv::Mat3b& img, cv::Rect area, double lo, double hi, const std::string& label);

}  // namespace bcnav::tools::report::plot
