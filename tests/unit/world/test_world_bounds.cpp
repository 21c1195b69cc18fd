// Every number of a world file is bounded to a physically meaningful range, and what the sensors
// derive from a world stays finite: one test per bound (refused just outside, accepted at the
// limit), the segfault that started it (issue 15: a world `bcnav-world check` accepted crashed
// `bcnav-world view` and the controller's camera) as a regression test, and the sensors' own
// guards against coordinates no world file can give any more.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim_backend/sensors/camera.hpp"
#include "sim_backend/sensors/laser.hpp"
#include "sim_backend/world/outline.hpp"
#include "sim_backend/world/texture_sampling.hpp"
#include "sim_backend/world/top_down_map.hpp"
#include "sim_backend/world/world_loader.hpp"
#include "tests/unit/world/world_test_util.hpp"

namespace bcnav::sim {
namespace {

using test::insert_after;
using test::kTinyWorld;
using test::replace_line;
using test::TempDir;

constexpr const char* kFile = "bounds.yaml";

// Loads `yaml` expecting a WorldError at `line` whose message (after "FILE:LINE: ") is exactly
// `reason`: the field, the allowed range and the value.
void expect_refused(const std::string& yaml, int line, const std::string& reason,
                    const std::string& base_dir = ".") {
  try {
    (void)load_world_string(yaml, kFile, base_dir);
    ADD_FAILURE() << "accepted; expected line " << line << ": " << reason << "\n" << yaml;
  } catch (const WorldError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.reason(), reason);
  }
}

World loads(const std::string& yaml) {
  return load_world_string(yaml, kFile, ".");
}

// The room of kTinyWorld (4 m square, spawn at its centre) scaled by `s`.
std::string room(const std::string& s, const std::string& spawn) {
  return replace_line(replace_line(10, "  - {polygon: [[0, 0], [" + s + ", 0], [" + s + ", " + s +
                                           "], [0, " + s + "]], texture: wall}"),
                      12, "  - {x: " + spawn + ", y: " + spawn + "}");
}

// ---- the crash (regression) -------------------------------------------------------------------

// The world that crashed `bcnav-world view` with SIGSEGV: a plausible room, 1e20 m across, its
// spawn in the middle. The floor's texture coordinate (5e19 m, 5e19 tiles) overflowed the
// sampler's integer conversion and indexed far outside the tile. Now refused, naming the
// first coordinate out of range.
TEST(WorldBounds, HugeRoomThatCrashedTheCameraIsRefused) {
  expect_refused(room("1e20", "5e19"), 10,
                 "walls[0].polygon[1][0]: must be from -1000 to 1000 m, got 1e+20");
  expect_refused(room("1e30", "5e29"), 10,
                 "walls[0].polygon[1][0]: must be from -1000 to 1000 m, got 1e+30");
}

// The same room at the largest size allowed loads and renders.
TEST(WorldBounds, LargestRoomLoadsAndRenders) {
  const World w = loads(room("1000", "500"));
  const Outline o = make_outline(w);
  CameraConfig cc;
  cc.width = 32;
  cc.height = 24;
  Camera cam(w, o, cc);
  std::vector<std::uint8_t> rgb(cam.bytes());
  cam.render(w.spawns[0], rgb);
  Laser laser(o, LaserConfig{});
  std::vector<float> ranges(24);
  laser.scan(w.spawns[0], ranges);
  for (const float r : ranges) EXPECT_TRUE(std::isfinite(r));
}

// The sensors' own guard: a pose far beyond any world (the tool's --pose takes any finite
// number) renders without reading outside a tile; the test world crashed here before.
TEST(WorldBounds, CameraFarFromTheWorldDoesNotCrash) {
  const World w = loads(kTinyWorld);
  const Outline o = make_outline(w);
  CameraConfig cc;
  cc.width = 32;
  cc.height = 24;
  Camera cam(w, o, cc);
  std::vector<std::uint8_t> rgb(cam.bytes());
  for (const double x : {5e19, -1e30, 1e300}) {
    cam.render({x, x, 0.3}, rgb);
  }
  EXPECT_THROW(cam.render({std::numeric_limits<double>::quiet_NaN(), 0, 0}, rgb),
               std::invalid_argument);
  EXPECT_THROW(cam.render({0, std::numeric_limits<double>::infinity(), 0}, rgb),
               std::invalid_argument);
}

TEST(WorldBounds, TileFractionStaysInTheTile) {
  const TilePlacement p = place_tile(TextureSpec{}, 256, 256);
  for (const double x :
       {5e19, -5e19, 1e300, 0x1p52, -0x1p63, 1e16 + 0.5, std::numeric_limits<double>::infinity(),
        std::numeric_limits<double>::quiet_NaN()}) {
    const float u = tile_fraction_u(p, x);
    const float v = tile_fraction_v(p, x);
    EXPECT_TRUE(u >= 0.f && u <= 1.f) << x << " -> " << u;
    EXPECT_TRUE(v >= 0.f && v <= 1.f) << x << " -> " << v;
  }
  EXPECT_FLOAT_EQ(tile_fraction_u(p, 2.25), 0.25f);  // within range: unchanged
}

// ---- one test per bound -----------------------------------------------------------------------

TEST(WorldBounds, Coordinates) {
  expect_refused(insert_after(10, "  - {from: [1, 1], to: [1001, 1], texture: wall}"), 11,
                 "walls[1].to[0]: must be from -1000 to 1000 m, got 1001");
  expect_refused(insert_after(10, "  - {from: [1, -1000.5], to: [1, 1], texture: wall}"), 11,
                 "walls[1].from[1]: must be from -1000 to 1000 m, got -1000.5");
  expect_refused(
      insert_after(12, "boxes: [{center: [2000, 1], size: [1, 1], height: 1, texture: wall}]"), 13,
      "boxes[0].center[0]: must be from -1000 to 1000 m, got 2000");
  expect_refused(
      insert_after(12, "cylinders: [{center: [1, 1e6], radius: 1, height: 1, texture: wall}]"), 13,
      "cylinders[0].center[1]: must be from -1000 to 1000 m, got 1000000");
  expect_refused(replace_line(12, "  - {x: 1e30, y: 2}"), 12,
                 "spawns[0].x: must be from -1000 to 1000 m, got 1e+30");
  expect_refused(replace_line(12, "  - {x: 2, y: -1e300}"), 12,
                 "spawns[0].y: must be from -1000 to 1000 m, got -1e+300");
  expect_refused(insert_after(12, "lights: {points: [{position: [5000, 2, 2]}]}"), 13,
                 "lights.points[0].position[0]: must be from -1000 to 1000 m, got 5000");
  // At the limit: accepted.
  EXPECT_EQ(loads(insert_after(10,
                               "  - {from: [-1000, -1000], to: [1000, -1000], height: 1, "
                               "texture: wall}"))
                .walls.size(),
            5u);
}

TEST(WorldBounds, Lengths) {
  expect_refused(insert_after(3, "ceiling_height: 100.5"), 4,
                 "ceiling_height: must be from 0.001 to 100 m, got 100.5");
  EXPECT_DOUBLE_EQ(loads(insert_after(3, "ceiling_height: 100")).ceiling_height, 100.0);
  expect_refused(insert_after(3, "robot_radius: 11"), 4,
                 "robot_radius: must be from 0.001 to 10 m, got 11");
  expect_refused(replace_line(5, "  wall: {kind: solid, colors: [[200, 50, 50]], tile: 1e9}"), 5,
                 "textures.wall.tile: must be from 0.001 to 1000 m, got 1000000000");
  expect_refused(replace_line(5, "  wall: {kind: solid, colors: [[200, 50, 50]], tile: 1e-9}"), 5,
                 "textures.wall.tile: must be a positive number of metres (at least 1 mm): from "
                 "0.001 to 1000 m, got 1e-09");
  EXPECT_DOUBLE_EQ(
      loads(replace_line(5, "  wall: {kind: solid, colors: [[200, 50, 50]], tile: 0.001}"))
          .textures[0]
          .spec()
          .tile_m,
      0.001);
  expect_refused(
      insert_after(12, "boxes: [{center: [1, 1], size: [0.5, 1e4], height: 1, texture: wall}]"), 13,
      "boxes[0].size: box sizes must be from 0.001 to 1000 m, got [0.5, 10000]");
  expect_refused(
      insert_after(12, "cylinders: [{center: [1, 1], radius: 501, height: 1, texture: wall}]"), 13,
      "cylinders[0].radius: must be from 0.001 to 500 m, got 501");
  // A height is bounded by the ceiling, the ceiling by 100 m.
  expect_refused(insert_after(3, "ceiling_height: 1e30"), 4,
                 "ceiling_height: must be from 0.001 to 100 m, got 1e+30");
}

TEST(WorldBounds, Angles) {
  expect_refused(replace_line(12, "  - {x: 2, y: 2, yaw_deg: 1e300}"), 12,
                 "spawns[0].yaw_deg: must be from -360 to 360 deg, got 1e+300");
  expect_refused(
      insert_after(12,
                   "boxes: [{center: [1, 1], size: [1, 1], yaw_deg: -361, height: 1, texture: "
                   "wall}]"),
      13, "boxes[0].yaw_deg: must be from -360 to 360 deg, got -361");
  EXPECT_NEAR(loads(replace_line(12, "  - {x: 2, y: 2, yaw_deg: -360}")).spawns[0].yaw, -2.0 * M_PI,
              1e-12);
}

TEST(WorldBounds, Light) {
  expect_refused(insert_after(12, "lights: {ambient: [0.3, 11, 0.3]}"), 13,
                 "lights.ambient[1]: must be from 0 to 10, got 11");
  expect_refused(insert_after(12, "lights: {ambient: [-0.1, 0.3, 0.3]}"), 13,
                 "lights.ambient[0]: must be from 0 to 10, got -0.1");
  expect_refused(
      insert_after(12, "lights: {points: [{position: [2, 2, 2], intensity: 1e38}]}"), 13,
      "lights.points[0].intensity: intensity must be positive, at most 10000, got 1e+38");
  expect_refused(insert_after(12, "lights: {points: [{position: [2, 2, 2], color: [1, 1, 20]}]}"),
                 13, "lights.points[0].color[2]: must be from 0 to 10, got 20");
  const World w = loads(insert_after(
      12,
      "lights: {ambient: [10, 0, 10], points: [{position: [2, 2, 2], intensity: 10000, "
      "color: [10, 10, 0]}]}"));
  EXPECT_DOUBLE_EQ(w.lighting.lights[0].intensity, 1e4);
}

TEST(WorldBounds, Counts) {
  std::string textures;
  for (int i = 0; i < 62; ++i) {  // and the two of kTinyWorld
    textures += "  t" + std::to_string(i) + ": {kind: solid, colors: [[1, 2, 3]]}\n";
  }
  EXPECT_EQ(loads(insert_after(6, textures.substr(0, textures.size() - 1))).textures.size(), 64u);
  expect_refused(insert_after(6, textures + "  t62: {kind: solid, colors: [[1, 2, 3]]}"), 5,
                 "textures: at most 64 textures, got 65");

  std::string spawns;
  for (int i = 0; i < 1000; ++i) spawns += "  - {x: 2, y: 2}\n";
  expect_refused(insert_after(11, spawns.substr(0, spawns.size() - 1)), 12,
                 "spawns: at most 1000 spawns, got 1001");

  // 10000 surfaces load (the room's 4 edges, 9996 more walls); one more is refused where it is.
  std::string walls;
  for (int i = 0; i < 9996; ++i) walls += "  - {from: [0.5, 0.5], to: [0.6, 0.5], texture: wall}\n";
  EXPECT_EQ(loads(insert_after(10, walls.substr(0, walls.size() - 1))).walls.size(), 10000u);
  expect_refused(
      insert_after(10, walls + "  - {from: [0.5, 0.5], to: [0.6, 0.5], texture: wall}"), 10007,
      "walls[9997]: too many surfaces: a world has at most 10000 walls (each polygon edge one), "
      "boxes and cylinders; this one would have 10001");
  expect_refused(
      insert_after(10, walls.substr(0, walls.size() - 1)) +
          "cylinders: [{center: [1, 1], radius: 0.1, height: 1, texture: wall}]\n",
      10009,
      "cylinders[0]: too many surfaces: a world has at most 10000 walls (each polygon edge one), "
      "boxes and cylinders; this one would have 10001");
}

TEST(WorldBounds, ImageTileSize) {
  const TempDir dir;
  ASSERT_TRUE(cv::imwrite((dir.path() / "wide.png").string(), cv::Mat3b(1, 4097, cv::Vec3b())));
  ASSERT_TRUE(cv::imwrite((dir.path() / "ok.png").string(), cv::Mat3b(1, 4096, cv::Vec3b())));
  const std::string ok = insert_after(6, "  poster: {kind: image, file: ok.png}");
  EXPECT_EQ(load_world_string(ok, kFile, dir.path().string()).textures[2].tile().cols, 4096);
  try {
    (void)load_world_string(insert_after(6, "  poster: {kind: image, file: wide.png}"), kFile,
                            dir.path().string());
    FAIL() << "accepted an image of 4097 pixels";
  } catch (const WorldError& e) {
    EXPECT_EQ(e.line(), 7);
    EXPECT_NE(e.reason().find("is 4097 x 1 pixels; an image tile has at most 4096 pixels per side"),
              std::string::npos)
        << e.reason();
  }
}

// The largest world at the tool's densest map would need a 2-million-pixel-wide image: refused
// with a message, not an allocation that fails or kills the process.
TEST(WorldBounds, TopDownMapTooLargeIsRefused) {
  const World w = loads(room("1000", "500"));
  MapStyle s;
  s.pixels_per_m = 1000.0;
  try {
    (void)render_top_down_map(w, s);
    FAIL() << "rendered a map of a million pixels a side";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("more than 8192 per side"), std::string::npos) << e.what();
  }
  s.pixels_per_m = 2.0;
  EXPECT_LE(render_top_down_map(w, s).cols, 8192);
}

}  // namespace
}  // namespace bcnav::sim
