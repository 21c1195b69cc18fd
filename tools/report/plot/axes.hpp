// A 2-D plot area inside an image: data ranges mapped to pixels, a frame with ticks, tick labels,
// axis labels and a title, and the marks the figures need (lines, points, vertical markers,
// bars, a legend). Marks are clipped to the plot area so an outlier cannot draw over the labels.
#pragma once

#include <opencv2/core.hpp>
#include <span>
#include <string>
#include <vector>

#include "tools/report/plot/canvas.hpp"

namespace bcnav::tools::report::plot {

struct Range {
  double lo = 0, hi = 1;
};

// The range of `v` (finite values only), widened by `pad` of its span on both sides; {0, 1}
// when there is nothing finite, and a span of at least 1e-9 otherwise.
Range data_range(std::span<const double> v, double pad = 0.05);

struct LegendEntry {
  std::string label;
  cv::Scalar colour;
};

class Axes {
 public:
  // `panel` is the whole area given to the plot; margins for labels are taken inside it.
  Axes(cv::Mat3b& img, cv::Rect panel, Range x, Range y);

  cv::Rect plot_area() const { return area_; }
  cv::Point to_px(double x, double y) const;

  void title(const std::string& s);
  void xlabel(const std::string& s);
  void ylabel(const std::string& s);
  // Frame, grid lines and tick labels; call after the marks so the frame stays on top.
  void frame();
  // Category labels under the x axis at x = 0, 1, 2, ... (bar charts) instead of numbers.
  void x_categories(const std::vector<std::string>& names);

  void line(std::span<const double> xs, std::span<const double> ys, const cv::Scalar& colour,
            int thickness = 1);
  void points(std::span<const double> xs, std::span<const double> ys, const cv::Scalar& colour,
              int radius = 1);
  void vline(double x, const cv::Scalar& colour, const std::string& label = {});
  void hline(double y, const cv::Scalar& colour, const std::string& label = {});
  // A bar centred at x, from 0 to y, `width` in x units.
  void bar(double x, double y, double width, const cv::Scalar& colour);
  void legend(const std::vector<LegendEntry>& entries);

 private:
  cv::Mat3b& img_;
  cv::Rect area_;
  Range x_, y_;
  bool categorical_x_ = false;
  std::vector<std::string> categories_;
};

}  // namespace bcnav::tools::report::plot
