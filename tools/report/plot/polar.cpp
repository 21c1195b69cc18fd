#include "tools/report/plot/polar.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

namespace bcnav::tools::report::plot {

cv::Point2d polar_point(cv::Point2d centre, double radius_px, int t, int d, double value) {
  const double a = 2.0 * std::numbers::pi * t / std::max(d, 1);
  // Image y grows downwards: ahead (a = 0) is -y, counter-clockwise (the robot's left) is -x.
  const double r = radius_px * std::clamp(value, 0.0, 1.0);
  return {centre.x - r * std::sin(a), centre.y - r * std::cos(a)};
}

cv::Mat3b polar_plot(int size, int cells, const std::vector<PolarCurve>& curves,
                     const std::string& title) {
  cv::Mat3b img = blank(size, size);
  const int title_h = 26, legend_h = 18 * static_cast<int>(curves.size()) + 6;
  const double radius = (size - title_h - legend_h - 44) / 2.0;
  const cv::Point2d c(size / 2.0, title_h + 26 + radius);
  const auto pt = [](cv::Point2d p) { return cv::Point(cvRound(p.x), cvRound(p.y)); };
  const TextStyle small{0.35, 1, kGrey};
  for (double ring : {0.25, 0.5, 0.75, 1.0}) {
    cv::circle(img, pt(c), cvRound(radius * ring), ring == 1.0 ? kGrey : kLightGrey, 1,
               cv::LINE_AA);
    text(img, ring == 1.0 ? "1" : std::to_string(ring).substr(1, ring == 0.5 ? 2 : 3),
         pt(c + cv::Point2d(3, -radius * ring - 2)), Align::kLeft, small);
  }
  for (int t = 0; t < cells; ++t) {
    cv::line(img, pt(c), pt(polar_point(c, radius, t, cells, 1.0)), kLightGrey, 1, cv::LINE_AA);
    // Cell numbers just outside the outer ring.
    const cv::Point2d lp = polar_point(c, radius + 10, t, cells, 1.0);
    // Cell 0 says what it is: the reader's anchor for "ahead" and the direction of counting.
    text(img, t == 0 ? "0 (ahead)" : std::to_string(t), pt(lp + cv::Point2d(0, 4)), Align::kCentre,
         t == 0 ? TextStyle{0.38, 1, kBlack} : small);
  }
  for (const auto& curve : curves) {
    std::vector<cv::Point> poly;
    for (int t = 0; t < std::min<int>(cells, static_cast<int>(curve.values.size())); ++t) {
      poly.push_back(
          pt(polar_point(c, radius, t, cells, curve.values[static_cast<std::size_t>(t)])));
    }
    if (poly.empty()) continue;
    cv::polylines(img, poly, true, curve.colour, 2, cv::LINE_AA);
    for (const auto& p : poly) cv::circle(img, p, 3, curve.colour, cv::FILLED, cv::LINE_AA);
  }
  // The robot: a small triangle pointing ahead.
  std::vector<cv::Point> robot{pt(c + cv::Point2d(0, -8)), pt(c + cv::Point2d(-5, 5)),
                               pt(c + cv::Point2d(5, 5))};
  cv::fillConvexPoly(img, robot, kBlack, cv::LINE_AA);
  text(img, title, {size / 2, 18}, Align::kCentre, {0.45, 1, kBlack});
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const int y = size - legend_h + 12 + 18 * static_cast<int>(i);
    cv::line(img, {12, y - 4}, {34, y - 4}, curves[i].colour, 2, cv::LINE_AA);
    text(img, curves[i].label, {40, y}, Align::kLeft, {0.4, 1, kBlack});
  }
  return img;
}

}  // namespace bcnav::tools::report::plot
