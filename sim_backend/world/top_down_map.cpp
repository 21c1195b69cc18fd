#include "sim_backend/world/top_down_map.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

namespace bcnav::sim {

namespace {

constexpr int kLegendPx = 44;
constexpr int kMaxMapPx = 8192;  // per side: 200 MB of BGR already, and the floor mask as much
constexpr int kMinLegendWidthPx = 300;
const cv::Scalar kBackground(245, 245, 245);
const cv::Scalar kInk(30, 30, 30);
const cv::Scalar kSpawn(40, 40, 215);  // BGR: red
const cv::Scalar kPath(200, 110, 20);  // BGR: blue

cv::Scalar bgr(const cv::Vec3f& rgb_mean, double k = 1.0) {
  return cv::Scalar(std::clamp(rgb_mean[2] * k, 0.0, 255.0),
                    std::clamp(rgb_mean[1] * k, 0.0, 255.0),
                    std::clamp(rgb_mean[0] * k, 0.0, 255.0));
}

cv::Vec3f texture_mean(const World& w, TextureId id, const cv::Vec3f& fallback) {
  return id < w.textures.size() ? w.textures[id].mean() : fallback;
}

cv::Point px(const World& w, const MapStyle& s, double x, double y) {
  const cv::Point2d p = map_pixel(w, s, x, y);
  return {static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))};
}

std::array<cv::Point, 4> box_corners(const World& w, const MapStyle& s, const Box& b) {
  const double c = std::cos(b.yaw);
  const double sn = std::sin(b.yaw);
  const double hx = 0.5 * b.size.x();
  const double hy = 0.5 * b.size.y();
  std::array<cv::Point, 4> out;
  const std::array<std::array<double, 2>, 4> k{{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}};
  for (std::size_t i = 0; i < 4; ++i) {
    const double lx = k[i][0] * hx;
    const double ly = k[i][1] * hy;
    out[i] = px(w, s, b.center.x() + c * lx - sn * ly, b.center.y() + sn * lx + c * ly);
  }
  return out;
}

int wall_thickness(const MapStyle& s) {
  return std::max(3, static_cast<int>(std::lround(0.1 * s.pixels_per_m)));
}

// The floor: what a flood fill from the spawns reaches inside the walls; the whole bounds
// rectangle when the walls do not close the spawns in.
cv::Mat1b floor_mask(const World& w, const MapStyle& s, cv::Size size) {
  cv::Mat1b barrier(size, 0);
  const int t = wall_thickness(s);
  for (const Wall& wall : w.walls) {
    cv::line(barrier, px(w, s, wall.a.x(), wall.a.y()), px(w, s, wall.b.x(), wall.b.y()), 255, t);
  }
  const Eigen::Vector4d bb = w.bounds();
  const cv::Rect rect(px(w, s, bb[0], bb[3]), px(w, s, bb[2], bb[1]) + cv::Point(1, 1));
  bool leaked = false;
  for (const Pose2& p : w.spawns) {
    const cv::Point seed = px(w, s, p.x, p.y);
    if (!cv::Rect(0, 0, size.width, size.height).contains(seed)) {
      continue;
    }
    if (barrier(seed) != 0) {
      continue;
    }
    cv::floodFill(barrier, seed, 128);
  }
  for (int x = 0; x < size.width && !leaked; ++x) {
    leaked = barrier(0, x) == 128 || barrier(size.height - 1, x) == 128;
  }
  for (int y = 0; y < size.height && !leaked; ++y) {
    leaked = barrier(y, 0) == 128 || barrier(y, size.width - 1) == 128;
  }
  cv::Mat1b in_bounds(size, 0);
  cv::rectangle(in_bounds, rect, 255, cv::FILLED);
  cv::Mat1b reached;
  cv::compare(barrier, 128, reached, cv::CMP_EQ);
  if (leaked || cv::countNonZero(reached) == 0) {
    return in_bounds;
  }
  // Let the floor run under the walls so that no background shows between floor and wall.
  cv::Mat1b mask;
  cv::dilate(reached, mask, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(t + 2, t + 2)));
  cv::bitwise_and(mask, in_bounds, mask);
  return mask;
}

void draw_legend(cv::Mat3b& img, const World& w, const MapStyle& s, int top) {
  const Eigen::Vector4d bb = w.bounds();
  char size_text[64];
  std::snprintf(size_text, sizeof size_text, "%.1f x %.1f m", bb[2] - bb[0], bb[3] - bb[1]);
  const std::string text =
      w.name + " (" + (w.test_world ? "test" : "train") + ", " + size_text + ")";
  const int baseline = top + kLegendPx / 2 + 5;
  cv::putText(img, text, {s.margin_px, baseline}, cv::FONT_HERSHEY_SIMPLEX, 0.45, kInk, 1,
              cv::LINE_AA);
  // Scale bar: 1 m, or 5 m when 1 m is too short to read.
  const double metres = s.pixels_per_m >= 25.0 ? 1.0 : 5.0;
  const int len = static_cast<int>(std::lround(metres * s.pixels_per_m));
  const int x1 = img.cols - s.margin_px;
  const int x0 = x1 - len;
  const int y = top + kLegendPx / 2;
  cv::line(img, {x0, y}, {x1, y}, kInk, 2);
  cv::line(img, {x0, y - 5}, {x0, y + 5}, kInk, 2);
  cv::line(img, {x1, y - 5}, {x1, y + 5}, kInk, 2);
  const std::string label = metres == 1.0 ? "1 m" : "5 m";
  cv::putText(img, label, {x0 + len / 2 - 12, y + 17}, cv::FONT_HERSHEY_SIMPLEX, 0.4, kInk, 1,
              cv::LINE_AA);
  // North arrow, left of the scale bar.
  const int nx = x0 - 30;
  cv::arrowedLine(img, {nx, y + 12}, {nx, y - 12}, kInk, 2, cv::LINE_AA, 0, 0.35);
  cv::putText(img, "N", {nx + 6, y + 12}, cv::FONT_HERSHEY_SIMPLEX, 0.4, kInk, 1, cv::LINE_AA);
}

}  // namespace

cv::Point2d map_pixel(const World& world, const MapStyle& style, double x, double y) {
  const Eigen::Vector4d bb = world.bounds();
  return {style.margin_px + (x - bb[0]) * style.pixels_per_m,
          style.margin_px + (bb[3] - y) * style.pixels_per_m};
}

cv::Mat3b render_top_down_map(const World& world, const MapStyle& style,
                              const std::vector<Pose2>& path) {
  const Eigen::Vector4d bb = world.bounds();
  const double ppm = style.pixels_per_m;
  const double span_w = std::ceil((bb[2] - bb[0]) * ppm) + 2.0 * style.margin_px + 1.0;
  const double span_h = std::ceil((bb[3] - bb[1]) * ppm) + 2.0 * style.margin_px + 1.0;
  if (!(span_w <= kMaxMapPx && span_h <= kMaxMapPx && ppm > 0.0)) {
    char why[160];
    std::snprintf(why, sizeof why,
                  "top-down map: %.0f x %.0f pixels at %g pixels per metre is more than %d per "
                  "side; use fewer pixels per metre",
                  span_w, span_h, ppm, kMaxMapPx);
    throw std::invalid_argument(why);
  }
  const int map_w = static_cast<int>(span_w);
  const int map_h = static_cast<int>(span_h);
  const int width = style.draw_legend ? std::max(map_w, kMinLegendWidthPx) : map_w;
  const int height = map_h + (style.draw_legend ? kLegendPx : 0);
  cv::Mat3b img(height, width);
  img.setTo(kBackground);

  // Floor and its 1 m grid.
  const cv::Vec3f floor_rgb = texture_mean(world, world.floor_texture, {200.f, 200.f, 200.f});
  {
    cv::Mat3b floor(img.size());
    floor.setTo(bgr(floor_rgb));
    if (style.draw_grid) {
      const cv::Scalar grid = bgr(floor_rgb, 0.82);
      for (double x = std::ceil(bb[0]); x <= bb[2]; x += 1.0) {
        cv::line(floor, px(world, style, x, bb[1]), px(world, style, x, bb[3]), grid, 1);
      }
      for (double y = std::ceil(bb[1]); y <= bb[3]; y += 1.0) {
        cv::line(floor, px(world, style, bb[0], y), px(world, style, bb[2], y), grid, 1);
      }
    }
    const cv::Mat1b mask = floor_mask(world, style, img.size());
    floor.copyTo(img, mask);
  }

  // Obstacles: filled, with a darkened outline.
  for (const Box& b : world.boxes) {
    const auto c = box_corners(world, style, b);
    const cv::Vec3f m = texture_mean(world, b.texture, {150.f, 150.f, 150.f});
    cv::fillConvexPoly(img, c.data(), 4, bgr(m), cv::LINE_AA);
    cv::polylines(img, std::vector<cv::Point>(c.begin(), c.end()), true, bgr(m, 0.5), 2,
                  cv::LINE_AA);
  }
  for (const Cylinder& cy : world.cylinders) {
    const cv::Vec3f m = texture_mean(world, cy.texture, {150.f, 150.f, 150.f});
    const cv::Point c = px(world, style, cy.center.x(), cy.center.y());
    const int r = std::max(2, static_cast<int>(std::lround(cy.radius * ppm)));
    cv::circle(img, c, r, bgr(m), cv::FILLED, cv::LINE_AA);
    cv::circle(img, c, r, bgr(m, 0.5), 2, cv::LINE_AA);
  }

  // Walls: a dark outline under all of them first, so joints stay continuous.
  const int t = wall_thickness(style);
  for (const Wall& w : world.walls) {
    const cv::Vec3f m = texture_mean(world, w.texture, {120.f, 120.f, 120.f});
    cv::line(img, px(world, style, w.a.x(), w.a.y()), px(world, style, w.b.x(), w.b.y()),
             bgr(m, 0.45), t + 2, cv::LINE_AA);
  }
  for (const Wall& w : world.walls) {
    const cv::Vec3f m = texture_mean(world, w.texture, {120.f, 120.f, 120.f});
    cv::line(img, px(world, style, w.a.x(), w.a.y()), px(world, style, w.b.x(), w.b.y()), bgr(m),
             std::max(1, t - 2), cv::LINE_AA);
  }

  if (path.size() >= 2) {
    std::vector<cv::Point> pts;
    pts.reserve(path.size());
    for (const Pose2& p : path) {
      pts.push_back(px(world, style, p.x, p.y));
    }
    cv::polylines(img, pts, false, kPath, 2, cv::LINE_AA);
  }

  if (style.draw_spawns) {
    const double arrow_m = std::max(0.5, 2.0 * world.robot_radius);
    for (std::size_t i = 0; i < world.spawns.size(); ++i) {
      const Pose2& p = world.spawns[i];
      const cv::Point c = px(world, style, p.x, p.y);
      const int r = std::max(3, static_cast<int>(std::lround(world.robot_radius * ppm)));
      cv::circle(img, c, r, kSpawn, 2, cv::LINE_AA);
      const cv::Point tip =
          px(world, style, p.x + arrow_m * std::cos(p.yaw), p.y + arrow_m * std::sin(p.yaw));
      cv::arrowedLine(img, c, tip, kSpawn, 2, cv::LINE_AA, 0, 0.3);
      cv::putText(img, std::to_string(i), c + cv::Point(r + 2, r + 10), cv::FONT_HERSHEY_SIMPLEX,
                  0.45, kSpawn, 1, cv::LINE_AA);
    }
  }

  if (style.draw_legend) {
    draw_legend(img, world, style, map_h);
  }
  return img;
}

}  // namespace bcnav::sim
