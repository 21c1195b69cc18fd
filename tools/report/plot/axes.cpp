#include "tools/report/plot/axes.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "tools/report/plot/ticks.hpp"

namespace bcnav::tools::report::plot {

namespace {
constexpr int kLeft = 62, kRight = 14, kTop = 30, kBottom = 46;
const TextStyle kTickStyle{0.38, 1, kBlack};
const TextStyle kLabelStyle{0.45, 1, kBlack};
}  // namespace

Range data_range(std::span<const double> v, double pad) {
  double lo = INFINITY, hi = -INFINITY;
  for (double x : v) {
    if (!std::isfinite(x)) continue;
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  if (!std::isfinite(lo)) return {0, 1};
  if (hi - lo < 1e-9) {
    const double half = std::max(std::abs(lo) * 0.05, 0.5e-9) + 0.5e-9;
    return {lo - half, hi + half};
  }
  const double p = (hi - lo) * pad;
  return {lo - p, hi + p};
}

Axes::Axes(cv::Mat3b& img, cv::Rect panel, Range x, Range y)
    : img_(img),
      area_(panel.x + kLeft, panel.y + kTop, std::max(10, panel.width - kLeft - kRight),
            std::max(10, panel.height - kTop - kBottom)),
      x_(x),
      y_(y) {
  if (!(x_.hi > x_.lo)) x_.hi = x_.lo + 1;
  if (!(y_.hi > y_.lo)) y_.hi = y_.lo + 1;
}

cv::Point Axes::to_px(double x, double y) const {
  const double u = (x - x_.lo) / (x_.hi - x_.lo);
  const double v = (y - y_.lo) / (y_.hi - y_.lo);
  return {area_.x + static_cast<int>(std::lround(u * (area_.width - 1))),
          area_.y + area_.height - 1 - static_cast<int>(std::lround(v * (area_.height - 1)))};
}

void Axes::title(const std::string& s) {
  text(img_, s, {area_.x + area_.width / 2, area_.y - 10}, Align::kCentre, {0.5, 1, kBlack});
}

void Axes::xlabel(const std::string& s) {
  text(img_, s, {area_.x + area_.width / 2, area_.y + area_.height + 38}, Align::kCentre,
       kLabelStyle);
}

void Axes::ylabel(const std::string& s) {
  vertical_text(img_, s, {area_.x - 50, area_.y + area_.height / 2}, kLabelStyle);
}

void Axes::x_categories(const std::vector<std::string>& names) {
  categorical_x_ = true;
  categories_ = names;
}

void Axes::frame() {
  const int bottom = area_.y + area_.height - 1;
  if (categorical_x_) {
    for (std::size_t i = 0; i < categories_.size(); ++i) {
      const cv::Point p = to_px(static_cast<double>(i), y_.lo);
      text(img_, categories_[i], {p.x, bottom + 16}, Align::kCentre, kTickStyle);
    }
  } else {
    for (double t : nice_ticks(x_.lo, x_.hi)) {
      const cv::Point p = to_px(t, y_.lo);
      cv::line(img_, {p.x, area_.y}, {p.x, bottom}, kLightGrey, 1);
      cv::line(img_, {p.x, bottom}, {p.x, bottom + 4}, kBlack, 1);
      text(img_, format_tick(t, x_.lo, x_.hi), {p.x, bottom + 17}, Align::kCentre, kTickStyle);
    }
  }
  for (double t : nice_ticks(y_.lo, y_.hi, 5)) {
    const cv::Point p = to_px(x_.lo, t);
    cv::line(img_, {area_.x, p.y}, {area_.x + area_.width - 1, p.y}, kLightGrey, 1);
    cv::line(img_, {area_.x - 4, p.y}, {area_.x, p.y}, kBlack, 1);
    text(img_, format_tick(t, y_.lo, y_.hi, 5), {area_.x - 6, p.y + 4}, Align::kRight, kTickStyle);
  }
  cv::rectangle(img_, area_, kBlack, 1);
}

void Axes::line(std::span<const double> xs, std::span<const double> ys, const cv::Scalar& colour,
                int thickness) {
  cv::Mat3b roi = img_(area_);
  const cv::Point off(area_.x, area_.y);
  bool have_prev = false;
  cv::Point prev;
  for (std::size_t i = 0; i < std::min(xs.size(), ys.size()); ++i) {
    if (!std::isfinite(xs[i]) || !std::isfinite(ys[i])) {
      have_prev = false;  // a gap, not a line through it
      continue;
    }
    const cv::Point p = to_px(xs[i], ys[i]) - off;
    if (have_prev) cv::line(roi, prev, p, colour, thickness, cv::LINE_AA);  // ROI clips
    prev = p;
    have_prev = true;
  }
}

void Axes::points(std::span<const double> xs, std::span<const double> ys, const cv::Scalar& colour,
                  int radius) {
  cv::Mat3b roi = img_(area_);
  const cv::Point off(area_.x, area_.y);
  for (std::size_t i = 0; i < std::min(xs.size(), ys.size()); ++i) {
    if (!std::isfinite(xs[i]) || !std::isfinite(ys[i])) continue;
    cv::circle(roi, to_px(xs[i], ys[i]) - off, radius, colour, cv::FILLED, cv::LINE_AA);
  }
}

void Axes::vline(double x, const cv::Scalar& colour, const std::string& label) {
  if (x < x_.lo || x > x_.hi) return;
  const cv::Point p = to_px(x, y_.hi);
  cv::line(img_, p, {p.x, area_.y + area_.height - 1}, colour, 1);
  if (!label.empty()) text(img_, label, {p.x + 3, area_.y + 12}, Align::kLeft, {0.35, 1, colour});
}

void Axes::hline(double y, const cv::Scalar& colour, const std::string& label) {
  if (y < y_.lo || y > y_.hi) return;
  const cv::Point p = to_px(x_.lo, y);
  cv::line(img_, p, {area_.x + area_.width - 1, p.y}, colour, 1, cv::LINE_AA);
  if (!label.empty()) {
    text(img_, label, {area_.x + area_.width - 4, p.y - 4}, Align::kRight, {0.35, 1, colour});
  }
}

void Axes::bar(double x, double y, double width, const cv::Scalar& colour) {
  const cv::Point a = to_px(x - width / 2, std::clamp(0.0, y_.lo, y_.hi));
  const cv::Point b = to_px(x + width / 2, std::clamp(y, y_.lo, y_.hi));
  cv::rectangle(img_, a, b, colour, cv::FILLED);
  cv::rectangle(img_, a, b, kBlack, 1);
}

void Axes::legend(const std::vector<LegendEntry>& entries) {
  if (entries.empty()) return;
  int w = 0;
  for (const auto& e : entries) w = std::max(w, text_size(e.label, kTickStyle).width);
  const int row = 16;
  const cv::Rect box(area_.x + area_.width - w - 40, area_.y + 6, w + 34,
                     row * static_cast<int>(entries.size()) + 6);
  cv::rectangle(img_, box, kWhite, cv::FILLED);
  cv::rectangle(img_, box, kGrey, 1);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const int y = box.y + 12 + row * static_cast<int>(i);
    cv::line(img_, {box.x + 5, y - 3}, {box.x + 23, y - 3}, entries[i].colour, 2, cv::LINE_AA);
    text(img_, entries[i].label, {box.x + 28, y + 1}, Align::kLeft, kTickStyle);
  }
}

}  // namespace bcnav::tools::report::plot
