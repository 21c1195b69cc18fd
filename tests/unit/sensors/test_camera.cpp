// The camera: pinhole geometry (a wall at a known distance fills the expected rows), what is
// seen over and on top of low obstacles, lighting, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <vector>

#include "sim_backend/sensors/camera.hpp"
#include "tests/unit/sensors/sensor_test_worlds.hpp"

namespace bcnav::sim {
namespace {

using test::add_box;
using test::add_cylinder;
using test::add_wall;
using test::empty_world;
using test::image_hash;
using test::kBlue;
using test::kGreen;
using test::kGrey;
using test::kRed;
using test::kYellow;

struct Image {
  int w = 0;
  int h = 0;
  std::vector<std::uint8_t> rgb;
  cv::Vec3b at(int row, int col) const {
    const std::size_t k = (static_cast<std::size_t>(row) * w + col) * 3;
    return {rgb[k], rgb[k + 1], rgb[k + 2]};
  }
  double brightness(int row, int col) const {
    const cv::Vec3b p = at(row, col);
    return (p[0] + p[1] + p[2]) / 3.0;
  }
};

Image render(const World& w, const CameraConfig& cfg, const Pose2& pose) {
  const Outline o = make_outline(w);
  Camera cam(w, o, cfg);
  Image img{cfg.width, cfg.height, std::vector<std::uint8_t>(cam.bytes())};
  cam.render(pose, img.rgb);
  return img;
}

double focal_px(const CameraConfig& cfg) {
  return 0.5 * cfg.width / std::tan(0.5 * cfg.hfov_rad);
}

// The row whose pixel centre has vertical slope k (rise per metre of distance along the axis).
double row_of_slope(const CameraConfig& cfg, double k) {
  return 0.5 * cfg.height - 0.5 - focal_px(cfg) * k;
}

// First and last row (top to bottom) of column `col` with colour c, if any.
std::optional<std::pair<int, int>> run_of(const Image& img, int col, const cv::Vec3b& c) {
  int first = -1;
  int last = -1;
  for (int r = 0; r < img.h; ++r) {
    if (img.at(r, col) == c) {
      if (first < 0) {
        first = r;
      }
      last = r;
    }
  }
  if (first < 0) {
    return std::nullopt;
  }
  return std::make_pair(first, last);
}

TEST(Camera, WallAtKnownDistanceFillsTheExpectedRows) {
  const CameraConfig cfg;  // 256x256, 56 deg, 1.6 m up, 0.2 m forward
  const double wall_h = 2.0;
  for (double d : {3.5, 4.0, 6.0, 10.0}) {
    World w = empty_world(2.5);
    add_wall(w, {cfg.forward_m + d, -60.0}, {cfg.forward_m + d, 60.0}, wall_h);
    const Image img = render(w, cfg, {0.0, 0.0, 0.0});
    // In a vertical plane, a pixel of slope k meets the plane x = D at z = h + k D, whatever
    // the column; the wall covers 0 <= z <= wall_h.
    const int top = static_cast<int>(std::ceil(row_of_slope(cfg, (wall_h - cfg.height_m) / d)));
    const int bottom = static_cast<int>(std::floor(row_of_slope(cfg, -cfg.height_m / d)));
    for (int col : {0, 64, cfg.width / 2, 200, cfg.width - 1}) {
      const auto run = run_of(img, col, kRed);
      ASSERT_TRUE(run) << "D " << d << " col " << col;
      EXPECT_NEAR(run->first, top, 1) << "D " << d << " col " << col;
      EXPECT_NEAR(run->second, bottom, 1) << "D " << d << " col " << col;
      // Nothing but wall in between, ceiling above, floor below.
      for (int r = run->first; r <= run->second; ++r) {
        ASSERT_EQ(img.at(r, col), kRed) << r;
      }
      for (int r = 0; r < run->first; ++r) {
        ASSERT_EQ(img.at(r, col), kBlue) << r;
      }
      for (int r = run->second + 1; r < img.h; ++r) {
        ASSERT_EQ(img.at(r, col), kGreen) << r;
      }
    }
  }
}

TEST(Camera, NarrowFieldOfViewAndOtherSizesScaleTheWall) {
  CameraConfig cfg;
  cfg.width = 160;
  cfg.height = 120;
  cfg.hfov_rad = 40.0 * std::numbers::pi / 180.0;
  cfg.height_m = 1.0;
  cfg.forward_m = 0.0;
  const double d = 5.0;
  World w = empty_world(3.0);
  add_wall(w, {d, -60.0}, {d, 60.0}, 1.5);
  const Image img = render(w, cfg, {0.0, 0.0, 0.0});
  const auto run = run_of(img, cfg.width / 2, kRed);
  ASSERT_TRUE(run);
  EXPECT_NEAR(run->first, std::ceil(row_of_slope(cfg, 0.5 / d)), 1);
  EXPECT_NEAR(run->second, std::floor(row_of_slope(cfg, -1.0 / d)), 1);
}

TEST(Camera, LeftOfTheRobotIsLeftInTheImage) {
  const CameraConfig cfg;
  World w = empty_world(2.5);
  add_wall(w, {20.0, -60.0}, {20.0, 60.0}, 2.5);
  add_cylinder(w, {4.2, 1.0}, 0.3, 2.5);  // 4 m ahead of the camera, 1 m to the left
  const Image img = render(w, cfg, {0.0, 0.0, 0.0});
  const int row = cfg.height / 2;
  int first = -1;
  int last = -1;
  for (int c = 0; c < cfg.width; ++c) {
    if (img.at(row, c) == kYellow) {
      if (first < 0) {
        first = c;
      }
      last = c;
    }
  }
  ASSERT_GE(first, 0);
  const double f = focal_px(cfg);
  const double centre_col = 0.5 * cfg.width - 0.5 - f * (1.0 / 4.0);
  EXPECT_NEAR(0.5 * (first + last), centre_col, 2.0);
  EXPECT_LT(last, cfg.width / 2);
  // Turning the robot left by the bearing of the cylinder puts it in the middle.
  const double bearing = std::atan2(1.0, 4.0);
  // The camera is 0.2 m ahead of the robot centre, so turn about the camera instead: put the
  // robot centre 0.2 m behind the camera position along the new heading.
  const Pose2 turned{0.2 - 0.2 * std::cos(bearing), -0.2 * std::sin(bearing), bearing};
  const Image img2 = render(w, cfg, turned);
  EXPECT_EQ(img2.at(row, cfg.width / 2), kYellow);
  EXPECT_EQ(img2.at(row, cfg.width / 2 - 1), kYellow);
}

TEST(Camera, TopsOfLowBoxesAndCylindersAreVisibleFromAbove) {
  const CameraConfig cfg;
  for (int kind = 0; kind < 2; ++kind) {
    World w = empty_world(2.5);
    add_wall(w, {30.0, -60.0}, {30.0, 60.0}, 2.5);
    const double h = 0.5;
    const Eigen::Vector2d c(cfg.forward_m + 3.0, 0.0);  // near side 2.5 m, far side 3.5 m
    if (kind == 0) {
      add_box(w, c, {1.0, 1.0}, h);
    } else {
      add_cylinder(w, c, 0.5, h);
    }
    const Image img = render(w, cfg, {0.0, 0.0, 0.0});
    const int col = cfg.width / 2;
    const auto run = run_of(img, col, kYellow);
    ASSERT_TRUE(run) << kind;
    const double far_top = row_of_slope(cfg, (h - cfg.height_m) / 3.5);
    const double near_top = row_of_slope(cfg, (h - cfg.height_m) / 2.5);
    const double near_bottom = row_of_slope(cfg, -cfg.height_m / 2.5);
    ASSERT_GT(near_top - far_top, 20.0);  // the top spans many rows
    EXPECT_NEAR(run->first, std::ceil(far_top), 1) << kind;
    // The near bottom edge is below the image here: the box reaches the bottom row.
    EXPECT_NEAR(run->second, std::min(std::floor(near_bottom), cfg.height - 1.0), 1) << kind;
    for (int r = run->first; r <= run->second; ++r) {
      ASSERT_EQ(img.at(r, col), kYellow) << r;
    }
    // Beyond the far edge: floor, then the distant wall.
    EXPECT_EQ(img.at(run->first - 2, col), kGreen);
    EXPECT_EQ(img.at(cfg.height / 2, col), kRed);
  }
}

TEST(Camera, RaysPassOverLowWallsToWhatIsBehind) {
  const CameraConfig cfg;
  World w = empty_world(2.5);
  add_wall(w, {cfg.forward_m + 3.0, -60.0}, {cfg.forward_m + 3.0, 60.0}, 1.2, 4);  // grey
  add_wall(w, {cfg.forward_m + 8.0, -60.0}, {cfg.forward_m + 8.0, 60.0}, 2.5, 0);  // red
  const Image img = render(w, cfg, {0.0, 0.0, 0.0});
  const int col = cfg.width / 2;
  const auto grey = run_of(img, col, kGrey);
  const auto red = run_of(img, col, kRed);
  ASSERT_TRUE(grey && red);
  EXPECT_NEAR(grey->first, std::ceil(row_of_slope(cfg, (1.2 - cfg.height_m) / 3.0)), 1);
  EXPECT_NEAR(grey->second, std::floor(row_of_slope(cfg, -cfg.height_m / 3.0)), 1);
  // Straight over the low wall's edge the far wall continues, up to the ceiling.
  EXPECT_EQ(red->second, grey->first - 1);
  EXPECT_NEAR(red->first, std::ceil(row_of_slope(cfg, (2.5 - cfg.height_m) / 8.0)), 1);
  // The floor between the walls is hidden (and the low wall reaches the bottom row).
  EXPECT_FALSE(run_of(img, col, kGreen));
  EXPECT_EQ(grey->second, cfg.height - 1);
}

TEST(Camera, FloorIsTexturedInWorldMetres) {
  CameraConfig cfg;
  cfg.forward_m = 0.0;
  World w = empty_world(2.5);
  const cv::Vec3b a{250, 250, 250};
  const cv::Vec3b b{10, 10, 10};
  // 2 m tile of 2x2 cells: 1 m squares, the cell at the tile's top-left corner is `a`.
  w.textures.push_back(test::checker_texture("checker", a, b, 2.0));
  w.floor_texture = static_cast<TextureId>(w.textures.size() - 1);
  const Pose2 pose{0.3, 0.4, 0.7};
  const Image img = render(w, cfg, pose);
  const double f = focal_px(cfg);
  int checked = 0;
  for (int row = cfg.height - 60; row < cfg.height; row += 7) {
    for (int col = 3; col < cfg.width; col += 11) {
      // Where the pixel centre meets the floor.
      const double sx = (0.5 * cfg.width - (col + 0.5)) / f;
      const double sy = (0.5 * cfg.height - (row + 0.5)) / f;
      const double t = cfg.height_m / -sy;  // along the optical axis
      const double lx = t;
      const double ly = t * sx;
      const double x = pose.x + std::cos(pose.yaw) * lx - std::sin(pose.yaw) * ly;
      const double y = pose.y + std::sin(pose.yaw) * lx + std::cos(pose.yaw) * ly;
      // Texture convention: u = x along the tile's columns, v = y upwards in the tile, rows
      // grow downwards; so cell column floor(x), cell row floor(-y) (mod 2).
      const double cx = x - std::floor(x);
      const double cy = -y - std::floor(-y);
      if (std::min({cx, 1.0 - cx, cy, 1.0 - cy}) < 0.1) {
        continue;  // too near a cell edge
      }
      const long cell = static_cast<long>(std::floor(x)) + static_cast<long>(std::floor(-y));
      const cv::Vec3b expected = (cell % 2 == 0) ? a : b;
      ASSERT_EQ(img.at(row, col), expected) << row << " " << col << " at " << x << "," << y;
      ++checked;
    }
  }
  EXPECT_GT(checked, 50);
}

TEST(Camera, PointLightsBrightenWhatFacesThem) {
  const CameraConfig cfg;
  World w = empty_world(2.5);
  w.lighting.ambient = Eigen::Vector3d(0.2, 0.2, 0.2);
  add_wall(w, {4.2, -60.0}, {4.2, 60.0}, 2.5, 4);  // grey
  const Image dark = render(w, cfg, {0.0, 0.0, 0.0});
  const int row = cfg.height / 2;
  // Ambient only: albedo * ambient exactly.
  EXPECT_EQ(dark.at(row, cfg.width / 2), cv::Vec3b(26, 26, 26));

  // A light behind the wall does not light its front.
  PointLight behind;
  behind.position = Eigen::Vector3d(6.0, 0.0, 1.6);
  behind.intensity = 5.0;
  w.lighting.lights = {behind};
  const Image back = render(w, cfg, {0.0, 0.0, 0.0});
  EXPECT_EQ(back.at(row, cfg.width / 2), cv::Vec3b(26, 26, 26));

  // A light in front, to the left: the left of the wall is brighter than the right.
  PointLight front;
  front.position = Eigen::Vector3d(3.2, 2.0, 1.6);
  front.intensity = 4.0;
  w.lighting.lights = {front};
  const Image lit = render(w, cfg, {0.0, 0.0, 0.0});
  const double f = focal_px(cfg);
  const int left_col = static_cast<int>(0.5 * cfg.width - f * (2.0 / 4.0));
  const int right_col = static_cast<int>(0.5 * cfg.width + f * (2.0 / 4.0));
  EXPECT_GT(lit.brightness(row, left_col), lit.brightness(row, right_col) + 10.0);
  EXPECT_GT(lit.brightness(row, right_col), dark.brightness(row, right_col));
  // Expected value at the wall point (4.2, 2.0, ~1.6) facing the light 1 m away: Lambert 1,
  // falloff 1 / (1 + 1): 128 * (0.2 + 4 * 0.5) = 281.6, clamped to 255.
  EXPECT_EQ(lit.at(row, left_col)[0], 255);
  // The floor under the light is brighter than the floor far away.
  const int floor_row = cfg.height - 1;
  EXPECT_GT(lit.brightness(floor_row, left_col), dark.brightness(floor_row, left_col));
  // Coloured light tints.
  w.lighting.lights[0].color = Eigen::Vector3d(1.0, 0.2, 0.2);
  w.lighting.lights[0].intensity = 1.0;
  const Image red = render(w, cfg, {0.0, 0.0, 0.0});
  const cv::Vec3b p = red.at(row, left_col);
  EXPECT_GT(p[0], p[1] + 20);
  EXPECT_EQ(p[1], p[2]);
}

World textured_room() {
  World w = empty_world(2.5);
  w.textures.push_back(test::checker_texture("c1", {200, 180, 150}, {90, 60, 40}, 0.8));
  w.textures.push_back(test::checker_texture("c2", {30, 90, 160}, {220, 220, 230}, 0.5, 4));
  const TextureId c1 = static_cast<TextureId>(w.textures.size() - 2);
  const TextureId c2 = c1 + 1;
  w.floor_texture = c2;
  add_wall(w, {-3.0, -3.0}, {3.0, -3.0}, 2.5, c1);
  add_wall(w, {3.0, -3.0}, {3.0, 3.0}, 2.5, c1);
  add_wall(w, {3.0, 3.0}, {-3.0, 3.0}, 2.5, 0);
  add_wall(w, {-3.0, 3.0}, {-3.0, -3.0}, 2.5, c1);
  add_wall(w, {0.0, 0.0}, {0.0, 2.0}, 1.2, 4);
  add_box(w, {1.5, -1.5}, {0.6, 0.4}, 0.6, 0.3);
  add_cylinder(w, {-1.5, 1.5}, 0.3, 1.0, c2);
  w.lighting.ambient = Eigen::Vector3d(0.4, 0.4, 0.4);
  PointLight l;
  l.position = Eigen::Vector3d(0.5, 0.5, 2.3);
  l.intensity = 2.0;
  w.lighting.lights = {l};
  return w;
}

TEST(Camera, SameSeedAndPoseGiveTheSameImage) {
  const World w = textured_room();
  const Outline o = make_outline(w);
  CameraConfig cfg;
  cfg.noise_std = 4.0;
  cfg.seed = 7;
  Camera a(w, o, cfg);
  Camera b(w, o, cfg);
  CameraConfig other = cfg;
  other.seed = 8;
  Camera c(w, o, other);
  std::vector<std::uint8_t> ia(a.bytes()), ib(b.bytes()), ic(c.bytes());
  const Pose2 pose{-1.0, -1.2, 0.6};
  for (int frame = 0; frame < 3; ++frame) {
    a.render(pose, ia);
    b.render(pose, ib);
    c.render(pose, ic);
    EXPECT_EQ(image_hash(ia), image_hash(ib)) << frame;
    EXPECT_NE(image_hash(ia), image_hash(ic)) << frame;
  }
  // A different pose gives a different picture.
  Camera d(w, o, cfg);
  std::vector<std::uint8_t> id(d.bytes());
  d.render({-1.0, -1.2, 0.65}, id);
  EXPECT_NE(image_hash(ia), image_hash(id));

  // Without noise, the same camera renders the same pose identically every time, and the
  // image hash is stable across runs and machines for this world (a regression guard only
  // within one build: it is compared with a second render, not a stored constant).
  cfg.noise_std = 0.0;
  Camera e(w, o, cfg);
  std::vector<std::uint8_t> ie1(e.bytes()), ie2(e.bytes());
  e.render(pose, ie1);
  e.render({2.0, 2.0, 2.0}, ie2);
  e.render(pose, ie2);
  EXPECT_EQ(ie1, ie2);
}

TEST(Camera, PixelNoiseHasTheConfiguredStd) {
  World w = empty_world(2.5);
  add_wall(w, {4.2, -60.0}, {4.2, 60.0}, 2.5, 4);  // uniform grey 128, away from the clamps
  w.ceiling_texture = 4;
  w.floor_texture = 4;
  const Outline o = make_outline(w);
  CameraConfig cfg;
  cfg.noise_std = 5.0;
  Camera cam(w, o, cfg);
  std::vector<std::uint8_t> img(cam.bytes());
  cam.render({0.0, 0.0, 0.0}, img);
  double sum = 0.0, sum2 = 0.0;
  for (std::uint8_t v : img) {
    const double e = v - 128.0;
    sum += e;
    sum2 += e * e;
  }
  const double n = static_cast<double>(img.size());
  const double mean = sum / n;
  const double std = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.1);
  // Rounding to integers adds 1/12 to the variance.
  EXPECT_NEAR(std, std::sqrt(25.0 + 1.0 / 12.0), 0.1);
}

TEST(Camera, RejectsBadConfigAndShortBuffers) {
  const World w = textured_room();
  const Outline o = make_outline(w);
  CameraConfig cfg;
  cfg.width = 0;
  EXPECT_THROW(Camera(w, o, cfg), std::invalid_argument);
  cfg = CameraConfig{};
  cfg.hfov_rad = 0.0;
  EXPECT_THROW(Camera(w, o, cfg), std::invalid_argument);
  World bad = w;
  bad.floor_texture = 99;
  EXPECT_THROW(Camera(bad, o, CameraConfig{}), std::invalid_argument);
  Camera cam(w, o, CameraConfig{});
  std::vector<std::uint8_t> small(cam.bytes() - 1);
  EXPECT_THROW(cam.render({}, small), std::invalid_argument);
}

}  // namespace
}  // namespace bcnav::sim
