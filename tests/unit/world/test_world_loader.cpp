// The world loader: a valid file loads as written; every kind of bad file is refused with the
// file, the line and the reason.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "sim_backend/world/world_loader.hpp"
#include "tests/unit/world/world_test_util.hpp"

namespace bcnav::sim {
namespace {

using test::insert_after;
using test::kTinyWorld;
using test::remove_line;
using test::replace_line;
using test::TempDir;

constexpr const char* kFile = "bad.yaml";

// Loads `yaml` expecting a WorldError at `line` whose reason contains `reason`.
void expect_refused(const std::string& yaml, int line, const std::string& reason,
                    const std::string& base_dir = ".") {
  try {
    (void)load_world_string(yaml, kFile, base_dir);
    ADD_FAILURE() << "accepted a bad world; expected line " << line << ": " << reason << "\n"
                  << yaml;
  } catch (const WorldError& e) {
    EXPECT_EQ(e.file(), kFile);
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(e.reason().find(reason), std::string::npos)
        << "reason \"" << e.reason() << "\" lacks \"" << reason << "\"";
    EXPECT_EQ(std::string(e.what()),
              std::string(kFile) + ":" + std::to_string(line) + ": " + e.reason());
  }
}

TEST(WorldLoader, TinyWorldLoadsAsWritten) {
  const World w = load_world_string(kTinyWorld, "tiny.yaml", ".");
  EXPECT_EQ(w.name, "tiny");
  EXPECT_FALSE(w.test_world);
  EXPECT_EQ(w.format_version, 1);
  ASSERT_EQ(w.textures.size(), 2u);
  EXPECT_EQ(w.textures[0].spec().name, "wall");
  EXPECT_EQ(w.floor_texture, 1u);
  EXPECT_EQ(w.ceiling_texture, 0u);
  ASSERT_EQ(w.walls.size(), 4u);  // a closed polygon of 4 points has 4 edges
  for (const Wall& wall : w.walls) {
    EXPECT_EQ(wall.source.line, 10);
    EXPECT_DOUBLE_EQ(wall.height, 2.5);  // defaults to the ceiling height
  }
  EXPECT_EQ(w.walls[3].a, Eigen::Vector2d(0, 4));
  EXPECT_EQ(w.walls[3].b, Eigen::Vector2d(0, 0));
  ASSERT_EQ(w.spawns.size(), 1u);
  EXPECT_NEAR(w.spawns[0].yaw, M_PI / 2, 1e-12);
  EXPECT_DOUBLE_EQ(w.robot_radius, 0.25);
  EXPECT_EQ(w.bounds(), Eigen::Vector4d(0, 0, 4, 4));
  EXPECT_EQ(w.lighting.lights.size(), 0u);
}

TEST(WorldLoader, ReadsEveryElement) {
  const std::string yaml = replace_line(12, R"(  - {x: 1, y: 1}
boxes: [{center: [3, 3], size: [0.4, 0.2], yaw_deg: 90, height: 0.5, texture: wall}]
cylinders: [{center: [1, 3], radius: 0.2, height: 1.5, texture: ground}]
lights: {ambient: [0.1, 0.2, 0.3], points: [{position: [2, 2, 2.4], intensity: 3, color: [1, 0.5, 0.25]}]}
description: "a test"
ceiling_height: 3
robot_radius: 0.3)");
  const World w = load_world_string(yaml, "x.yaml", ".");
  EXPECT_EQ(w.description, "a test");
  EXPECT_DOUBLE_EQ(w.ceiling_height, 3.0);
  EXPECT_DOUBLE_EQ(w.walls[0].height, 3.0);
  EXPECT_DOUBLE_EQ(w.robot_radius, 0.3);
  ASSERT_EQ(w.boxes.size(), 1u);
  EXPECT_EQ(w.boxes[0].source.line, 13);
  EXPECT_NEAR(w.boxes[0].yaw, M_PI / 2, 1e-12);
  EXPECT_EQ(w.boxes[0].size, Eigen::Vector2d(0.4, 0.2));
  ASSERT_EQ(w.cylinders.size(), 1u);
  EXPECT_EQ(w.cylinders[0].texture, 1u);
  EXPECT_EQ(w.cylinders[0].source.line, 14);
  EXPECT_EQ(w.lighting.ambient, Eigen::Vector3d(0.1, 0.2, 0.3));
  ASSERT_EQ(w.lighting.lights.size(), 1u);
  EXPECT_EQ(w.lighting.lights[0].position, Eigen::Vector3d(2, 2, 2.4));
  EXPECT_DOUBLE_EQ(w.lighting.lights[0].intensity, 3.0);
  EXPECT_EQ(w.lighting.lights[0].color, Eigen::Vector3d(1, 0.5, 0.25));
}

TEST(WorldLoader, OpenPolygonAndSegmentsKeepTheirLines) {
  const std::string yaml = replace_line(
      10, R"(  - {polygon: [[0, 0], [4, 0], [4, 4]], closed: false, height: 2, texture: wall}
  - from: [4, 4]
    to: [0, 4]
    texture: wall
  - {polygon: [[0, 4],
               [0, 0]], closed: false, texture: wall})");
  const World w = load_world_string(yaml, "x.yaml", ".");
  ASSERT_EQ(w.walls.size(), 4u);
  EXPECT_EQ(w.walls[0].source.line, 10);
  EXPECT_DOUBLE_EQ(w.walls[0].height, 2.0);
  EXPECT_EQ(w.walls[2].source.line, 11);
  EXPECT_EQ(w.walls[3].source.line, 14);
}

// ---- one test per kind of bad file -----------------------------------------------------------

TEST(WorldLoaderErrors, YamlSyntaxError) {
  expect_refused(replace_line(3, "role: train: yes"), 3, "YAML syntax error");
  // An unclosed flow map is noticed where the next entry starts.
  expect_refused(replace_line(10, "  - {polygon: [[0, 0], [4, 0], [4, 4], [0, 4]], texture: wall"),
                 12, "YAML syntax error");
  expect_refused(
      replace_line(6, "\tground: {kind: checkers, colors: [[0, 0, 0], [255, 255, 255]]}"), 6,
      "YAML syntax error");
}

TEST(WorldLoaderErrors, EmptyFile) {
  expect_refused("# nothing here\n", 1, "empty world file");
}

TEST(WorldLoaderErrors, NotAMap) {
  expect_refused("- 1\n- 2\n", 1, "a world file is a map");
}

TEST(WorldLoaderErrors, MissingVersion) {
  expect_refused(remove_line(1), 1, "missing format version");
}

TEST(WorldLoaderErrors, UnknownVersion) {
  expect_refused(replace_line(1, "bcnav_world: 2"), 1, "unknown format version 2");
  // The version is checked first, so a newer file with new keys names the version.
  expect_refused("# from the future\nbcnav_world: 7\nhover_height: 1\n", 2,
                 "unknown format version 7 (this build reads version 1)");
  expect_refused(replace_line(1, "bcnav_world: one"), 1, "expected an integer");
}

TEST(WorldLoaderErrors, UnknownKeyWithSuggestion) {
  expect_refused(
      replace_line(10, "  - {polygon: [[0, 0], [4, 0], [4, 4], [0, 4]], hieght: 2, texture: wall}"),
      10, "unknown key 'hieght' in walls[0] (did you mean 'height'?)");
  expect_refused(replace_line(11, "spawn:"), 11, "unknown key 'spawn' (did you mean 'spawns'?)");
  expect_refused(insert_after(3, "colour_depth: 8"), 4, "unknown key 'colour_depth' (allowed:");
}

TEST(WorldLoaderErrors, DuplicateKey) {
  expect_refused(insert_after(3, "role: test"), 4, "key 'role' given twice (first on line 3)");
  expect_refused(insert_after(5, "  wall: {kind: solid, colors: [[1, 2, 3]]}"), 6,
                 "texture 'wall' defined twice");
}

TEST(WorldLoaderErrors, WrongTypes) {
  expect_refused(
      replace_line(10,
                   "  - {polygon: [[0, 0], [4, 0], [4, 4], [0, 4]], height: tall, texture: wall}"),
      10, "walls[0].height: expected a finite number, got 'tall'");
  expect_refused(replace_line(12, "  - {x: [2], y: 2}"), 12,
                 "spawns[0].x: expected a finite number");
  expect_refused(
      replace_line(10, "  - {polygon: [[0, 0], [4, 0, 1], [4, 4], [0, 4]], texture: wall}"), 10,
      "walls[0].polygon[1]: expected a list of 2 numbers");
  expect_refused(replace_line(replace_line(10, "#"), 9, "walls: {a: 1}"), 9,
                 "walls: expected a list, got a map");
  expect_refused(replace_line(5, "  wall: {kind: solid, colors: [[200, 50, 300]]}"), 5,
                 "must be an integer from 0 to 255, got 300");
  expect_refused(replace_line(5, "  wall: {kind: solid, colors: [200, 50, 30]}"), 5,
                 "a colour is a list of 3 integers");
  expect_refused(replace_line(12, "  - {x: .nan, y: 2}"), 12, "expected a finite number");
}

TEST(WorldLoaderErrors, MissingRequiredKey) {
  expect_refused(remove_line(2), 1, "missing 'name'");
  expect_refused(replace_line(10, "  - {polygon: [[0, 0], [4, 0], [4, 4], [0, 4]]}"), 10,
                 "walls[0]: missing 'texture'");
  expect_refused(replace_line(10, "  - {from: [0, 0], texture: wall}"), 10,
                 "walls[0]: missing 'to'");
  expect_refused(replace_line(10, "  - {texture: wall}"), 10,
                 "a wall needs 'from' and 'to', or 'polygon'");
}

TEST(WorldLoaderErrors, BadRole) {
  expect_refused(replace_line(3, "role: training"), 3, "role must be 'train' or 'test'");
}

TEST(WorldLoaderErrors, ZeroLengthWall) {
  expect_refused(insert_after(10, "  - {from: [1, 1], to: [1, 1.0004], texture: wall}"), 11,
                 "zero-length wall");
  expect_refused(replace_line(10, R"(  - polygon:
      - [0, 0]
      - [4, 0]
      - [4, 0]
      - [0, 4]
    texture: wall)"),
                 13, "zero-length wall: polygon points 1 and 2");
  expect_refused(
      replace_line(10, "  - {polygon: [[0, 0], [4, 0], [4, 4], [0, 4], [0, 0]], texture: wall}"),
      10, "last point repeats its first");
}

TEST(WorldLoaderErrors, PolygonWithTooFewPoints) {
  expect_refused(replace_line(10, "  - {polygon: [[0, 0], [4, 0]], texture: wall}"), 10,
                 "a closed polygon needs at least 3 points, got 2");
  expect_refused(replace_line(10, "  - {polygon: [[0, 0]], closed: false, texture: wall}"), 10,
                 "an open polygon needs at least 2 points, got 1");
}

TEST(WorldLoaderErrors, NonPositiveSizes) {
  expect_refused(
      replace_line(10, "  - {polygon: [[0, 0], [4, 0], [4, 4], [0, 4]], height: 0, texture: wall}"),
      10, "walls[0].height: must be a positive number");
  expect_refused(
      insert_after(10, "boxes: [{center: [1, 1], size: [0.5, -1], height: 1, texture: wall}]"), 11,
      "box sizes must be positive");
  expect_refused(
      insert_after(10, "cylinders: [{center: [1, 1], radius: 0, height: 1, texture: wall}]"), 11,
      "cylinders[0].radius: must be a positive number");
  expect_refused(insert_after(10, "ceiling_height: -2.5"), 11,
                 "ceiling_height: must be a positive");
  expect_refused(
      replace_line(10, "  - {polygon: [[0, 0], [4, 0], [4, 4], [0, 4]], height: 3, texture: wall}"),
      10, "above the ceiling");
}

TEST(WorldLoaderErrors, UndefinedTexture) {
  expect_refused(replace_line(10, "  - {polygon: [[0, 0], [4, 0], [4, 4], [0, 4]], texture: wal}"),
                 10, "walls[0].texture: undefined texture 'wal' (defined: ground, wall)");
  expect_refused(replace_line(7, "floor: grass"), 7, "undefined texture 'grass'");
}

TEST(WorldLoaderErrors, UnknownTextureKind) {
  expect_refused(replace_line(5, "  wall: {kind: brick, colors: [[200, 50, 50]]}"), 5,
                 "unknown texture kind 'brick' (known: solid, bricks,");
}

TEST(WorldLoaderErrors, WrongNumberOfColours) {
  expect_refused(replace_line(5, "  wall: {kind: bricks, colors: [[200, 50, 50]]}"), 5,
                 "kind 'bricks' takes 2 to 3 colors, got 1");
  expect_refused(replace_line(5, "  wall: {kind: bricks}"), 5, "missing 'colors'");
}

TEST(WorldLoaderErrors, MissingTextureFile) {
  expect_refused(insert_after(6, "  poster: {kind: image, file: textures/missing.png, tile: 2}"), 7,
                 "texture image file 'textures/missing.png' not found");
  expect_refused(insert_after(6, "  poster: {kind: image}"), 7, "an image texture needs 'file'");
}

TEST(WorldLoaderErrors, UnreadableTextureFile) {
  const TempDir dir;
  dir.write("textures/not_an_image.png", "this is text, not a PNG\n");
  expect_refused(insert_after(6, "  poster: {kind: image, file: textures/not_an_image.png}"), 7,
                 "cannot read image file", dir.path().string());
}

TEST(WorldLoaderErrors, SpawnInsideAWall) {
  expect_refused(
      replace_line(12, "  - {x: 0.1, y: 2}"), 12,
      "spawn at (0.1, 2): the robot disk (radius 0.25 m) overlaps a wall (line 10), 0.1 m away");
  // A wider robot does not fit where the default one does.
  expect_refused(insert_after(12, "robot_radius: 2.1"), 12, "overlaps a wall (line 10)");
}

TEST(WorldLoaderErrors, SpawnInsideAnObstacle) {
  expect_refused(
      insert_after(12, "boxes: [{center: [2, 2], size: [1, 1], height: 1, texture: wall}]"), 12,
      "spawn at (2, 2) is inside a box (line 13)");
  expect_refused(
      insert_after(12, "cylinders: [{center: [2.3, 2], radius: 0.2, height: 1, texture: wall}]"),
      12, "overlaps a cylinder (line 13)");
}

TEST(WorldLoaderErrors, SpawnOutsideTheWorld) {
  expect_refused(replace_line(12, "  - {x: 7, y: 2}"), 12, "lies outside the world bounds");
}

TEST(WorldLoaderErrors, NoSpawns) {
  expect_refused(replace_line(replace_line(12, "#"), 11, "spawns: []"), 11, "no spawns");
  expect_refused(replace_line(replace_line(12, "#"), 11, "#"), 1, "no spawns");
}

TEST(WorldLoaderErrors, NoGeometry) {
  expect_refused(replace_line(replace_line(10, "#"), 9, "walls: []"), 1,
                 "no walls, boxes or cylinders");
}

TEST(WorldLoaderErrors, BadLights) {
  expect_refused(insert_after(12, "lights: {points: [{position: [2, 2, 3.0]}]}"), 13,
                 "a light must hang above the floor and not above the ceiling");
  expect_refused(insert_after(12, "lights: {points: [{position: [2, 2, 2], intensity: -1}]}"), 13,
                 "intensity must be positive");
  expect_refused(insert_after(12, "lights: {ambient: [0.3, 0.3]}"), 13,
                 "expected a list of 3 numbers");
}

// ---- files, paths and built-in names ---------------------------------------------------------

TEST(WorldLoaderFiles, ErrorsNameTheFileOnDisk) {
  const TempDir dir;
  const std::string path = dir.write("broken.yaml", replace_line(1, "bcnav_world: 3"));
  try {
    (void)load_world_file(path);
    FAIL() << "accepted a world of version 3";
  } catch (const WorldError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 1);
    EXPECT_EQ(std::string(e.what()), path + ":1: " + e.reason());
  }
}

TEST(WorldLoaderFiles, MissingFileHasNoLine) {
  try {
    (void)load_world_file("no/such/world.yaml");
    FAIL();
  } catch (const WorldError& e) {
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(std::string(e.what()), "no/such/world.yaml: no such world file");
  }
}

TEST(WorldLoaderFiles, ImagePathsResolveAgainstTheWorldFolder) {
  const TempDir dir;
  cv::Mat3b img(4, 8, cv::Vec3b(255, 0, 0));  // BGR blue
  img(0, 0) = cv::Vec3b(0, 0, 255);           // BGR red, top left
  std::filesystem::create_directories(dir.path() / "textures");
  ASSERT_TRUE(cv::imwrite((dir.path() / "textures" / "poster.png").string(), img));
  const std::string path =
      dir.write("sub/../room.yaml",
                insert_after(6, "  poster: {kind: image, file: textures/poster.png, tile: 2}"));
  const World w = load_world(path);
  ASSERT_EQ(w.textures.size(), 3u);
  const Texture& t = w.textures[2];
  EXPECT_EQ(t.spec().kind, TextureKind::kImage);
  ASSERT_EQ(t.tile().size(), cv::Size(8, 4));
  EXPECT_EQ(t.tile()(1, 1), cv::Vec3b(0, 0, 255));  // stored RGB: blue
  EXPECT_EQ(t.tile()(0, 0), cv::Vec3b(255, 0, 0));  // red
  EXPECT_EQ(w.source_path, path);
}

TEST(WorldLoaderFiles, NamesAndPaths) {
  const TempDir dir;
  const std::string path = dir.write("w.yml", kTinyWorld);
  EXPECT_EQ(load_world(path).name, "tiny");
  try {
    (void)load_world("no_such_world");
    FAIL();
  } catch (const WorldError& e) {
    EXPECT_EQ(e.file(), "no_such_world");
    EXPECT_NE(e.reason().find("no built-in world"), std::string::npos);
    EXPECT_NE(e.reason().find(kDefaultWorld), std::string::npos) << e.reason();
  }
}

TEST(WorldLoaderFiles, WorldsDirFollowsTheEnvironment) {
  const TempDir dir;
  dir.write("zeta.yaml", kTinyWorld);
  dir.write("alpha.yaml", kTinyWorld);
  dir.write("notes.txt", "not a world");
  const std::string old = std::getenv("BCNAV_WORLDS_DIR") ? std::getenv("BCNAV_WORLDS_DIR") : "";
  ::setenv("BCNAV_WORLDS_DIR", dir.path().c_str(), 1);
  EXPECT_EQ(worlds_dir(), dir.path().string());
  EXPECT_EQ(builtin_world_names(), (std::vector<std::string>{"alpha", "zeta"}));
  EXPECT_EQ(load_world("zeta").name, "tiny");
  if (old.empty())
    ::unsetenv("BCNAV_WORLDS_DIR");
  else
    ::setenv("BCNAV_WORLDS_DIR", old.c_str(), 1);
}

}  // namespace
}  // namespace bcnav::sim

namespace bcnav::sim {
namespace {

// The example in docs/world-format.md is a valid world.
TEST(WorldLoaderFiles, DocumentedExampleLoads) {
  const std::filesystem::path doc =
      std::filesystem::path(BCNAV_WORLDS_DIR) / ".." / ".." / "docs" / "world-format.md";
  std::ifstream in(doc);
  ASSERT_TRUE(in) << doc;
  std::string line, yaml;
  bool inside = false;
  while (std::getline(in, line)) {
    if (!inside && line == "```yaml") {
      inside = true;
    } else if (inside && line == "```") {
      break;
    } else if (inside) {
      yaml += line + "\n";
    }
  }
  ASSERT_FALSE(yaml.empty());
  const TempDir dir;
  std::filesystem::create_directories(dir.path() / "textures");
  ASSERT_TRUE(cv::imwrite((dir.path() / "textures" / "poster.png").string(),
                          cv::Mat3b(64, 128, cv::Vec3b(10, 200, 30))));
  const World w = load_world_file(dir.write("my_room.yaml", yaml));
  EXPECT_EQ(w.name, "my_room");
  EXPECT_EQ(w.walls.size(), 4u);
  EXPECT_EQ(w.spawns.size(), 2u);
  EXPECT_EQ(w.textures.size(), 4u);
}

}  // namespace
}  // namespace bcnav::sim
