#include "tools/report/plot/colormap.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "tools/report/plot/canvas.hpp"
#include "tools/report/plot/ticks.hpp"

namespace bcnav::tools::report::plot {

namespace {
// viridis at u = 0, 0.125, ..., 1 (RGB), from matplotlib's table.
constexpr std::array<std::array<double, 3>, 9> kViridis{{{68, 1, 84},
                                                         {71, 44, 122},
                                                         {59, 81, 139},
                                                         {44, 113, 142},
                                                         {33, 144, 141},
                                                         {39, 173, 129},
                                                         {92, 200, 99},
                                                         {170, 220, 50},
                                                         {253, 231, 37}}};
}  // namespace

cv::Vec3b viridis(double u) {
  if (!(u > 0.0)) u = 0.0;  // also NaN
  u = std::min(u, 1.0);
  const double f = u * static_cast<double>(kViridis.size() - 1);
  const auto i = std::min(static_cast<std::size_t>(f), kViridis.size() - 2);
  const double w = f - static_cast<double>(i);
  cv::Vec3b out;
  for (int c = 0; c < 3; ++c) {
    const double v = kViridis[i][static_cast<std::size_t>(c)] * (1.0 - w) +
                     kViridis[i + 1][static_cast<std::size_t>(c)] * w;
    out[2 - c] = static_cast<uchar>(std::lround(v));  // RGB table -> BGR pixel
  }
  return out;
}

cv::Vec3b viridis(double v, double lo, double hi) {
  return viridis(hi > lo ? (v - lo) / (hi - lo) : 0.0);
}

void colour_bar(cv::Mat3b& img, cv::Rect area, double lo, double hi, const std::string& label) {
  const int bar_w = std::min(16, area.width / 4);
  const int top = area.y + 6, bottom = area.y + area.height - 6;
  for (int y = top; y <= bottom; ++y) {
    const double u = static_cast<double>(bottom - y) / std::max(1, bottom - top);
    cv::line(img, {area.x, y}, {area.x + bar_w, y}, cv::Scalar(viridis(u)), 1);
  }
  cv::rectangle(img, {area.x, top}, {area.x + bar_w, bottom}, kBlack, 1);
  const TextStyle small{0.38, 1, kBlack};
  int widest = 0;
  for (double t : nice_ticks(lo, hi, 5)) {
    const int y = bottom - static_cast<int>(std::lround((t - lo) / (hi - lo) * (bottom - top)));
    cv::line(img, {area.x + bar_w, y}, {area.x + bar_w + 4, y}, kBlack, 1);
    const std::string s = format_tick(t, lo, hi);
    widest = std::max(widest, text_size(s, small).width);
    text(img, s, {area.x + bar_w + 6, y + 4}, Align::kLeft, small);
  }
  vertical_text(img, label, {area.x + bar_w + 16 + widest, (top + bottom) / 2}, small);
}

}  // namespace bcnav::tools::report::plot
