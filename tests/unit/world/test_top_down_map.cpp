// The top-down map shows the floor, walls, obstacles and spawns where they are.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sim_backend/world/top_down_map.hpp"
#include "sim_backend/world/world_loader.hpp"

namespace bcnav::sim {
namespace {

// A 4 m square room with a red wall, a grey floor, a green box and a blue pillar.
const char* kRoom = R"(bcnav_world: 1
name: map_room
role: train
textures:
  red: {kind: solid, colors: [[200, 30, 30]]}
  grey: {kind: solid, colors: [[128, 128, 128]]}
  green: {kind: solid, colors: [[20, 180, 20]]}
  blue: {kind: solid, colors: [[20, 20, 200]]}
floor: grey
ceiling: grey
walls:
  - {polygon: [[0, 0], [4, 0], [4, 4], [0, 4]], texture: red}
boxes: [{center: [3, 3], size: [0.6, 0.4], yaw_deg: 30, height: 1, texture: green}]
cylinders: [{center: [1, 3], radius: 0.3, height: 1, texture: blue}]
spawns: [{x: 2, y: 1, yaw_deg: 90}]
)";

cv::Vec3b at(const cv::Mat3b& img, const World& w, const MapStyle& s, double x, double y) {
  const cv::Point2d p = map_pixel(w, s, x, y);
  return img(static_cast<int>(std::lround(p.y)), static_cast<int>(std::lround(p.x)));
}

int colour_distance(const cv::Vec3b& a, const cv::Vec3b& b) {
  return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
}

TEST(WorldMap, TransformPutsNorthUp) {
  const World w = load_world_string(kRoom, "room.yaml", ".");
  MapStyle s;
  s.pixels_per_m = 40.0;
  s.margin_px = 10;
  EXPECT_EQ(map_pixel(w, s, 0, 4), cv::Point2d(10, 10));    // North-West corner top left
  EXPECT_EQ(map_pixel(w, s, 4, 0), cv::Point2d(170, 170));  // South-East corner bottom right
  const cv::Mat3b img = render_top_down_map(w, s);
  EXPECT_GE(img.cols, 170);
  EXPECT_GE(img.rows, 171);
}

TEST(WorldMap, DrawsWallsObstaclesAndFloorWhereTheyAre) {
  const World w = load_world_string(kRoom, "room.yaml", ".");
  MapStyle s;
  const cv::Mat3b img = render_top_down_map(w, s);
  const cv::Vec3b floor(128, 128, 128);
  EXPECT_EQ(at(img, w, s, 1.5, 1.5), floor);
  EXPECT_EQ(at(img, w, s, 2.5, 2.5), floor);
  // Walls in their colour (BGR), at the middle of each side.
  for (const auto& [x, y] : {std::pair{2.0, 0.0}, {4.0, 2.0}, {2.0, 4.0}, {0.0, 2.5}}) {
    EXPECT_LT(colour_distance(at(img, w, s, x, y), cv::Vec3b(30, 30, 200)), 10) << x << ", " << y;
  }
  EXPECT_LT(colour_distance(at(img, w, s, 3.0, 3.0), cv::Vec3b(20, 180, 20)), 10);
  EXPECT_LT(colour_distance(at(img, w, s, 1.0, 3.0), cv::Vec3b(200, 20, 20)), 10);
  // Outside the room: the background, not the floor.
  EXPECT_NE(at(img, w, s, -0.3, -0.3), floor);
  // The spawn is drawn (its arrow points North from (2, 1)).
  EXPECT_NE(at(img, w, s, 2.0, 1.3), floor);
}

TEST(WorldMap, DrawsThePath) {
  const World w = load_world_string(kRoom, "room.yaml", ".");
  MapStyle s;
  s.draw_spawns = false;
  s.draw_grid = false;
  const cv::Vec3b floor(128, 128, 128);
  EXPECT_EQ(at(render_top_down_map(w, s), w, s, 1.5, 1.5), floor);
  const cv::Mat3b img = render_top_down_map(w, s, {{0.5, 0.5, 0}, {2.5, 2.5, 0}});
  EXPECT_NE(at(img, w, s, 1.5, 1.5), floor);
}

TEST(WorldMap, FloorStaysInsideTheWalls) {
  const World w = load_world("train_l_shape");  // the North-East quarter is outside the L
  MapStyle s;
  const cv::Mat3b img = render_top_down_map(w, s);
  const cv::Vec3b inside = at(img, w, s, 2.5, 7.0);
  const cv::Vec3b outside = at(img, w, s, 10.0, 9.0);
  EXPECT_GT(colour_distance(inside, outside), 20);
}

TEST(WorldMap, EveryBuiltInWorldShowsItsWalls) {
  for (const std::string& name : builtin_world_names()) {
    const World w = load_world(name);
    MapStyle s;
    s.draw_spawns = false;
    const cv::Mat3b img = render_top_down_map(w, s);
    const cv::Vec3f f = w.textures[w.floor_texture].mean();
    const cv::Vec3b floor(cv::saturate_cast<uchar>(f[2]), cv::saturate_cast<uchar>(f[1]),
                          cv::saturate_cast<uchar>(f[0]));
    for (const Wall& wall : w.walls) {
      const Eigen::Vector2d m = 0.5 * (wall.a + wall.b);
      EXPECT_GT(colour_distance(at(img, w, s, m.x(), m.y()), floor), 30)
          << name << ": wall of line " << wall.source.line << " does not show";
    }
  }
}

}  // namespace
}  // namespace bcnav::sim
