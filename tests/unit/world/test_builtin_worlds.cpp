// The shipped worlds: all load, are closed, leave room to drive, and the test worlds use only
// textures that no training world uses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "sim_backend/world/outline.hpp"
#include "sim_backend/world/world_loader.hpp"

namespace bcnav::sim {
namespace {

const std::vector<std::string> kTrain = {"train_corridors", "train_l_shape", "train_open_square",
                                         "train_partitions", "train_pillars"};
const std::vector<std::string> kTest = {"test_boxes_room", "test_maze", "test_u_shape"};

std::vector<World> load_all() {
  std::vector<World> worlds;
  for (const std::string& name : builtin_world_names()) worlds.push_back(load_world(name));
  return worlds;
}

const std::vector<World>& all_worlds() {
  static const std::vector<World> worlds = load_all();
  return worlds;
}

TEST(WorldBuiltin, EightWorldsFiveTrainThreeTest) {
  std::vector<std::string> expected = kTrain;
  expected.insert(expected.end(), kTest.begin(), kTest.end());
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(builtin_world_names(), expected);
  for (const World& w : all_worlds()) {
    const bool listed_test = std::find(kTest.begin(), kTest.end(), w.name) != kTest.end();
    EXPECT_EQ(w.test_world, listed_test) << w.name;
  }
  EXPECT_FALSE(load_world(kDefaultWorld).test_world);
}

TEST(WorldBuiltin, NamesMatchFilesAndLookRight) {
  for (const std::string& name : builtin_world_names()) {
    const World w = load_world(name);
    EXPECT_EQ(w.name, name);
    EXPECT_FALSE(w.description.empty()) << name;
    EXPECT_DOUBLE_EQ(w.ceiling_height, 2.5) << name;
    for (const Wall& wall : w.walls) EXPECT_DOUBLE_EQ(wall.height, 2.5) << name;
    const Eigen::Vector4d b = w.bounds();
    const double across = std::max(b[2] - b[0], b[3] - b[1]);
    EXPECT_GE(across, 5.0) << name;
    EXPECT_LE(across, 15.0) << name;
    EXPECT_GE(w.spawns.size(), 3u) << name;
    EXPECT_GE(w.lighting.lights.size(), 1u) << name;
    EXPECT_LE(w.lighting.lights.size(), 4u) << name;
    for (const PointLight& l : w.lighting.lights) {
      EXPECT_GE(l.position.z(), w.ceiling_height - 0.5) << name << ": light far below the ceiling";
      EXPECT_TRUE(l.position.x() > b[0] && l.position.x() < b[2] && l.position.y() > b[1] &&
                  l.position.y() < b[3])
          << name << ": light outside the world";
    }
  }
}

TEST(WorldBuiltin, EveryTextureIsUsed) {
  for (const World& w : all_worlds()) {
    std::set<TextureId> used = {w.floor_texture, w.ceiling_texture};
    for (const Wall& x : w.walls) used.insert(x.texture);
    for (const Box& x : w.boxes) used.insert(x.texture);
    for (const Cylinder& x : w.cylinders) used.insert(x.texture);
    for (TextureId id = 0; id < w.textures.size(); ++id) {
      EXPECT_TRUE(used.count(id)) << w.name << ": texture '" << w.textures[id].spec().name
                                  << "' is never used";
    }
  }
}

TEST(WorldBuiltin, ClosedAroundEverySpawn) {
  for (const World& w : all_worlds()) {
    const Outline outline = make_outline(w);
    for (std::size_t s = 0; s < w.spawns.size(); ++s) {
      const Eigen::Vector2d p(w.spawns[s].x, w.spawns[s].y);
      for (int deg = 0; deg < 360; ++deg) {
        const double a = deg * M_PI / 180.0;
        const auto hit = cast_ray(outline, p, {std::cos(a), std::sin(a)}, 20.0);
        EXPECT_TRUE(hit.has_value())
            << w.name << " spawn " << s << ": a ray at " << deg << " deg leaves the world";
      }
    }
  }
}

TEST(WorldBuiltin, SpawnsHaveClearance) {
  for (const World& w : all_worlds()) {
    const Outline outline = make_outline(w);
    for (std::size_t s = 0; s < w.spawns.size(); ++s) {
      const Eigen::Vector2d p(w.spawns[s].x, w.spawns[s].y);
      for_each_within(outline, p, 0.9, [&](const Proximity& q) {
        ADD_FAILURE() << w.name << " spawn " << s << " is " << q.distance
                      << " m from a surface; the robot needs room to turn";
      });
    }
  }
}

// Closest distance between two segments (0 if they cross or touch).
double segment_distance(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                        const Eigen::Vector2d& c, const Eigen::Vector2d& d) {
  const auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
    return u.x() * v.y() - u.y() * v.x();
  };
  const double d1 = cross(b - a, c - a);
  const double d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c);
  const double d4 = cross(d - c, b - c);
  if (((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0) return 0.0;
  const auto point_seg = [](const Eigen::Vector2d& p, const Eigen::Vector2d& s0,
                            const Eigen::Vector2d& s1) {
    const Eigen::Vector2d e = s1 - s0;
    if (e.squaredNorm() == 0.0) return (p - s0).norm();
    const double t = std::clamp((p - s0).dot(e) / e.squaredNorm(), 0.0, 1.0);
    return (p - (s0 + t * e)).norm();
  };
  return std::min({point_seg(a, c, d), point_seg(b, c, d), point_seg(c, a, b), point_seg(d, a, b)});
}

// Any two surfaces either touch (they are joined) or leave a gap of at least 2 m, so that the
// robot, which turns away when something is closer than 2 m ahead, still gets through.
TEST(WorldBuiltin, GapsAreAtLeastTwoMetres) {
  constexpr double kMinGap = 2.0;
  for (const World& w : all_worlds()) {
    const Outline o = make_outline(w);
    const std::size_t ns = o.segments.size();
    const std::size_t nc = o.circles.size();
    const auto check = [&](double d, std::uint32_t id_a, std::uint32_t id_b) {
      if (id_a == id_b || d < 1e-6) return;
      EXPECT_GE(d, kMinGap - 1e-9) << w.name << ": surfaces " << id_a << " and " << id_b
                                   << " leave a gap of only " << d << " m";
    };
    for (std::size_t i = 0; i < ns; ++i) {
      const OutlineSegment& s = o.segments[i];
      for (std::size_t j = i + 1; j < ns; ++j) {
        const OutlineSegment& t = o.segments[j];
        check(segment_distance(s.a, s.b, t.a, t.b), s.surface_id, t.surface_id);
      }
      for (const OutlineCircle& c : o.circles) {
        check(segment_distance(s.a, s.b, c.center, c.center) - c.radius, s.surface_id,
              c.surface_id);
      }
    }
    for (std::size_t i = 0; i < nc; ++i) {
      for (std::size_t j = i + 1; j < nc; ++j) {
        const OutlineCircle& a = o.circles[i];
        const OutlineCircle& b = o.circles[j];
        check((a.center - b.center).norm() - a.radius - b.radius, a.surface_id, b.surface_id);
      }
    }
  }
}

using Appearance = std::tuple<TextureKind, std::vector<std::array<int, 3>>, std::string>;

Appearance appearance(const TextureSpec& s) {
  std::vector<std::array<int, 3>> colors;
  for (const cv::Vec3b& c : s.colors) colors.push_back({c[0], c[1], c[2]});
  return {s.kind, colors, s.kind == TextureKind::kImage ? s.image_path : std::string()};
}

// The paper's protocol: the test environments have novel textures. A texture is its kind and
// its colours (the seed and scale only vary the same look); floor and ceiling count too.
TEST(WorldBuiltin, TestWorldsUseOnlyNovelTextures) {
  std::set<Appearance> training;
  for (const World& w : all_worlds()) {
    if (w.test_world) continue;
    for (const Texture& t : w.textures) training.insert(appearance(t.spec()));
  }
  ASSERT_FALSE(training.empty());
  int test_textures = 0;
  for (const World& w : all_worlds()) {
    if (!w.test_world) continue;
    for (const Texture& t : w.textures) {
      ++test_textures;
      EXPECT_FALSE(training.count(appearance(t.spec())))
          << w.name << ": texture '" << t.spec().name << "' (" << to_string(t.spec().kind)
          << ") also appears in a training world";
    }
  }
  EXPECT_GE(test_textures, 9);
}

// Stricter than the protocol asks, and true of the shipped worlds: no colour of a test
// texture appears in any training texture at all.
TEST(WorldBuiltin, TestWorldColoursAreNew) {
  std::set<std::array<int, 3>> training;
  for (const World& w : all_worlds()) {
    if (w.test_world) continue;
    for (const Texture& t : w.textures) {
      for (const cv::Vec3b& c : t.spec().colors) training.insert({c[0], c[1], c[2]});
    }
  }
  for (const World& w : all_worlds()) {
    if (!w.test_world) continue;
    for (const Texture& t : w.textures) {
      for (const cv::Vec3b& c : t.spec().colors) {
        EXPECT_FALSE(training.count({c[0], c[1], c[2]}))
            << w.name << ": texture '" << t.spec().name << "' reuses a training colour";
      }
    }
  }
}

TEST(WorldBuiltin, TrainingWorldsShowManyTextures) {
  std::set<Appearance> training;
  for (const World& w : all_worlds()) {
    if (!w.test_world) {
      for (const Texture& t : w.textures) training.insert(appearance(t.spec()));
    }
  }
  EXPECT_GE(training.size(), 12u);
  std::set<TextureKind> kinds;
  for (const Appearance& a : training) kinds.insert(std::get<0>(a));
  EXPECT_GE(kinds.size(), 6u);
}

}  // namespace
}  // namespace bcnav::sim
