// The world generator: 50 seeds give worlds the real loader accepts, that keep the built-in
// worlds' rules (2 m gaps, 0.9 m around spawns, closed), vary in layout, texture kind and colour
// over the whole colour space, are the same bytes for the same seed, and whose walls the camera
// sees. One process (bcnav_gtest ONE_PROCESS): the 50 worlds are generated once for all tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include "sim_backend/sensors/camera.hpp"
#include "sim_backend/world/generated_world_files.hpp"
#include "sim_backend/world/generator_rng.hpp"
#include "sim_backend/world/outline.hpp"
#include "sim_backend/world/world_generator.hpp"
#include "sim_backend/world/world_loader.hpp"
#include "tests/unit/world/world_test_util.hpp"

namespace bcnav::sim {
namespace {

constexpr int kWorlds = 50;
constexpr std::uint64_t kSetSeed = 1;

struct Generated {
  std::vector<std::string> yaml;
  std::vector<LayoutKind> layouts;
  std::vector<World> worlds;  // as the loader read the text (inside generate_world)
};

// The worlds of set 1 (the names and seeds the tools give them). A world costs a load (its
// textures), so each is loaded once here; WrittenFilesAreTheGeneratedWorlds loads files too.
const Generated& generated() {
  static const Generated g = [] {
    Generated out;
    for (int i = 0; i < kWorlds; ++i) {
      GeneratedWorld w = generate_world({}, generated_world_seed(kSetSeed, i),
                                        generated_world_name("gen", kSetSeed, i));
      out.yaml.push_back(std::move(w.yaml));
      out.layouts.push_back(w.layout);
      out.worlds.push_back(std::move(w.world));
    }
    return out;
  }();
  return g;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// write_generated_worlds writes exactly the generated text, and the loader reads the files.
TEST(WorldGenerator, WrittenFilesAreTheGeneratedWorlds) {
  test::TempDir dir;
  const std::string folder = (dir.path() / "worlds").string();
  const auto files = write_generated_worlds({}, kSetSeed, 3, folder);
  ASSERT_EQ(files.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    const GeneratedWorldFile& f = files[static_cast<std::size_t>(i)];
    EXPECT_EQ(f.path, folder + "/gen_1_" + std::to_string(i) + ".yaml");
    EXPECT_EQ(read_file(f.path), generated().yaml[static_cast<std::size_t>(i)]);
    const World w = load_world(f.path);
    EXPECT_EQ(w.name, f.name);
    EXPECT_EQ(w.spawns.size(), f.spawns);
    EXPECT_EQ(w.walls.size(), f.walls);
    EXPECT_EQ(f.layout, generated().layouts[static_cast<std::size_t>(i)]);
    const std::string line = describe(f);
    EXPECT_EQ(line.rfind(f.name, 0), 0u) << line;
    EXPECT_NE(line.find(to_string(f.layout)), std::string::npos) << line;
  }
  // Another prefix names the files and worlds after it.
  const auto other = write_generated_worlds({}, 9, 1, folder, "extra");
  EXPECT_EQ(load_world(other[0].path).name, "extra_9_0");
}

TEST(WorldGenerator, FiftySeedsLoadCleanlyAsTrainingWorlds) {
  const Generated& g = generated();
  ASSERT_EQ(g.worlds.size(), static_cast<std::size_t>(kWorlds));
  for (int i = 0; i < kWorlds; ++i) {
    const World& w = g.worlds[static_cast<std::size_t>(i)];
    EXPECT_EQ(w.name, "gen_1_" + std::to_string(i));
    EXPECT_EQ(g.yaml[static_cast<std::size_t>(i)].rfind("# Generated training world", 0), 0u);
    EXPECT_NE(g.yaml[static_cast<std::size_t>(i)].find("\nrole: train\n"), std::string::npos);
    EXPECT_FALSE(w.test_world) << w.name;
    EXPECT_FALSE(w.description.empty()) << w.name;
    const Eigen::Vector4d b = w.bounds();
    EXPECT_GE(std::min(b[2] - b[0], b[3] - b[1]), 6.0 - 1e-9) << w.name;
    EXPECT_LE(std::max(b[2] - b[0], b[3] - b[1]), 16.0 + 1e-9) << w.name;
    EXPECT_GE(w.spawns.size(), 4u) << w.name;
    ASSERT_GE(w.lighting.lights.size(), 1u) << w.name;
    EXPECT_LE(w.lighting.lights.size(), 6u) << w.name;
    for (int c = 0; c < 3; ++c) {
      EXPECT_GE(w.lighting.ambient[c], 0.15 - 1e-9) << w.name;
      EXPECT_LE(w.lighting.ambient[c], 0.6 + 1e-9) << w.name;
    }
    for (const PointLight& l : w.lighting.lights) {
      EXPECT_LE(l.position.z(), w.ceiling_height - 0.1 + 1e-9)
          << w.name << ": light not under the ceiling";
      EXPECT_GE(l.position.z(), w.ceiling_height - 0.3 - 1e-9) << w.name;
      EXPECT_TRUE(l.position.x() > b[0] && l.position.x() < b[2] && l.position.y() > b[1] &&
                  l.position.y() < b[3])
          << w.name << ": light outside the world";
      EXPECT_GE(l.color.minCoeff(), 0.85 - 1e-9) << w.name << ": light colour too far from white";
    }
    for (const Texture& t : w.textures) {
      EXPECT_NE(t.spec().kind, TextureKind::kImage) << w.name;
      EXPECT_GE(t.spec().tile_m, 0.3 - 1e-9) << w.name;
      EXPECT_LE(t.spec().tile_m, 3.0 + 1e-9) << w.name;
    }
    for (const Box& x : w.boxes) {
      EXPECT_GE(x.height, 0.35 - 1e-9) << w.name << ": a crate the laser (at 0.3 m) cannot see";
      EXPECT_LE(x.height, 1.5 + 1e-9) << w.name;
    }
  }
}

TEST(WorldGenerator, EveryTextureIsUsed) {
  for (const World& w : generated().worlds) {
    std::set<TextureId> used = {w.floor_texture, w.ceiling_texture};
    for (const Wall& x : w.walls) used.insert(x.texture);
    for (const Box& x : w.boxes) used.insert(x.texture);
    for (const Cylinder& x : w.cylinders) used.insert(x.texture);
    EXPECT_EQ(used.size(), w.textures.size()) << w.name << ": a texture is defined but not used";
  }
}

TEST(WorldGenerator, SameSeedSameBytesOtherSeedsDiffer) {
  const GeneratorConfig config;
  const std::string a = generate_world_yaml(config, 12345, "w");
  EXPECT_EQ(a, generate_world_yaml(config, 12345, "w"));
  EXPECT_EQ(a, generate_world(config, 12345, "w").yaml);
  EXPECT_NE(a, generate_world_yaml(config, 12346, "w"));
  // The set written by the tools is the same as generating each world on its own.
  EXPECT_EQ(generated().yaml[3],
            generate_world_yaml(config, generated_world_seed(kSetSeed, 3), "gen_1_3"));
  std::set<std::string> distinct(generated().yaml.begin(), generated().yaml.end());
  EXPECT_EQ(distinct.size(), generated().yaml.size());
  std::set<std::uint64_t> seeds;
  for (int i = 0; i < 1000; ++i) seeds.insert(generated_world_seed(kSetSeed, i));
  EXPECT_EQ(seeds.size(), 1000u);
  EXPECT_NE(generated_world_seed(1, 0), generated_world_seed(2, 0));
}

// The seed's draws are pinned: the same integers on every platform, so the same worlds.
// The values are those of xoshiro256** seeded by splitmix64, computed independently.
TEST(WorldGenerator, RandomNumbersArePinned) {
  GeneratorRng rng(42);
  EXPECT_EQ(rng.next(), 0x15780b2e0c2ec716ULL);
  EXPECT_EQ(rng.next(), 0x6104d9866d113a7eULL);
  EXPECT_EQ(rng.next(), 0xae17533239e499a1ULL);
  GeneratorRng draws(42);
  std::vector<int> got;
  for (int i = 0; i < 8; ++i) got.push_back(draws.range(0, 99));
  EXPECT_EQ(got, (std::vector<int>{8, 37, 68, 92, 99, 76, 71, 85}));
  EXPECT_EQ(generated_world_seed(1, 0), 2664811142908272097ULL);
  EXPECT_EQ(generated_world_seed(1, 1), 16288728904254865169ULL);
}

TEST(WorldGenerator, VariesLayoutsAndTextureKinds) {
  const Generated& g = generated();
  std::set<LayoutKind> layouts(g.layouts.begin(), g.layouts.end());
  EXPECT_EQ(layouts.size(), static_cast<std::size_t>(kLayoutKindCount));
  for (std::size_t i = 0; i < g.worlds.size(); ++i) {
    EXPECT_NE(g.yaml[i].find(std::string("layout ") + to_string(g.layouts[i])), std::string::npos);
  }
  std::set<TextureKind> kinds;
  std::set<double> tiles;
  std::set<TextureKind> floor_kinds;
  int boxes = 0, cylinders = 0, low_boxes = 0;
  for (const World& w : g.worlds) {
    for (const Texture& t : w.textures) {
      kinds.insert(t.spec().kind);
      tiles.insert(t.spec().tile_m);
    }
    floor_kinds.insert(w.textures[w.floor_texture].spec().kind);
    boxes += static_cast<int>(w.boxes.size());
    cylinders += static_cast<int>(w.cylinders.size());
    for (const Box& b : w.boxes) low_boxes += b.height < 1.0 ? 1 : 0;
  }
  EXPECT_EQ(kinds.size(), 8u) << "every kind but image";
  EXPECT_GE(tiles.size(), 15u);
  EXPECT_GE(floor_kinds.size(), 5u);
  EXPECT_GE(boxes, 20);
  EXPECT_GE(cylinders, 20);
  EXPECT_GE(low_boxes, 5);
}

TEST(WorldGenerator, OnlyTheLayoutsAsked) {
  GeneratorConfig config;
  config.layouts = {LayoutKind::kCorridors};
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    const GeneratedWorld g = generate_world(config, seed, "c");
    EXPECT_EQ(g.layout, LayoutKind::kCorridors);
    EXPECT_EQ(g.world.description.rfind("Corridors", 0), 0u) << g.world.description;
    EXPECT_GE(g.world.walls.size(), 8u) << "an outline and at least one block";
  }
  LayoutKind k;
  EXPECT_TRUE(layout_kind_from_string("u_shape", k));
  EXPECT_EQ(k, LayoutKind::kUShape);
  EXPECT_FALSE(layout_kind_from_string("octagon", k));
}

TEST(WorldGenerator, BadNameOrConfigIsRefused) {
  EXPECT_THROW(generate_world({}, 1, ""), std::invalid_argument);
  EXPECT_THROW(generate_world({}, 1, "a b"), std::invalid_argument);
  EXPECT_THROW(generate_world({}, 1, "x: y"), std::invalid_argument);
  GeneratorConfig none;
  none.max_attempts = 0;
  EXPECT_THROW(generate_world(none, 1, "w"), std::invalid_argument);
  GeneratorConfig wide;
  wide.avoid_color_tolerance = 200;
  EXPECT_THROW(generate_world(wide, 1, "w"), std::invalid_argument);
  test::TempDir dir;
  EXPECT_THROW(write_generated_worlds({}, 1, -1, dir.path().string()), std::invalid_argument);
  EXPECT_THROW(write_generated_worlds({}, 1, 1, dir.path().string(), "a/b"), std::invalid_argument);
}

// Mean wall colours over the 50 worlds reach both dark (< 60) and light (> 200) in every
// channel, and some walls are grey and some saturated.
TEST(WorldGenerator, WallColoursCoverTheColourSpace) {
  cv::Vec3f lo(255.f, 255.f, 255.f), hi(0.f, 0.f, 0.f);
  int grey = 0, saturated = 0;
  for (const World& w : generated().worlds) {
    for (const Wall& x : w.walls) {
      const cv::Vec3f m = w.textures[x.texture].mean();
      for (int c = 0; c < 3; ++c) {
        lo[c] = std::min(lo[c], m[c]);
        hi[c] = std::max(hi[c], m[c]);
      }
      const float spread = std::max({m[0], m[1], m[2]}) - std::min({m[0], m[1], m[2]});
      grey += spread < 15.f ? 1 : 0;
      saturated += spread > 120.f ? 1 : 0;
    }
  }
  for (int c = 0; c < 3; ++c) {
    EXPECT_LT(lo[c], 60.f) << "channel " << c;
    EXPECT_GT(hi[c], 200.f) << "channel " << c;
  }
  EXPECT_GE(grey, 5);
  EXPECT_GE(saturated, 5);
}

// The colours to avoid (a test world's) are kept away from.
TEST(WorldGenerator, AvoidsTheColoursAsked) {
  std::vector<World> tests;
  for (const std::string& name : builtin_world_names()) {
    World w = load_world(name);
    if (w.test_world) tests.push_back(std::move(w));
  }
  GeneratorConfig config;
  config.avoid_colors = texture_colors(tests);
  ASSERT_GE(config.avoid_colors.size(), 10u);
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const World w = generate_world(config, seed, "w").world;
    for (const Texture& t : w.textures) {
      for (const cv::Vec3b& c : t.spec().colors) {
        for (const cv::Vec3b& a : config.avoid_colors) {
          const int d =
              std::max({std::abs(c[0] - a[0]), std::abs(c[1] - a[1]), std::abs(c[2] - a[2])});
          EXPECT_GT(d, config.avoid_color_tolerance) << "seed " << seed;
        }
      }
    }
  }
}

// Closest distance between two segments (0 if they cross or touch); as the built-in worlds'
// test (test_builtin_worlds.cpp) measures it.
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

TEST(WorldGenerator, GapsAreAtLeastTwoMetres) {
  constexpr double kMinGap = 2.0;
  int touching = 0;
  for (const World& w : generated().worlds) {
    const Outline o = make_outline(w);
    const auto check = [&](double d, std::uint32_t id_a, std::uint32_t id_b) {
      if (id_a == id_b) return;
      if (d < 1e-6) {
        ++touching;
        return;
      }
      EXPECT_GE(d, kMinGap - 1e-9) << w.name << ": surfaces " << id_a << " and " << id_b
                                   << " leave a gap of only " << d << " m";
    };
    for (std::size_t i = 0; i < o.segments.size(); ++i) {
      const OutlineSegment& s = o.segments[i];
      for (std::size_t j = i + 1; j < o.segments.size(); ++j) {
        const OutlineSegment& t = o.segments[j];
        check(segment_distance(s.a, s.b, t.a, t.b), s.surface_id, t.surface_id);
      }
      for (const OutlineCircle& c : o.circles) {
        check(segment_distance(s.a, s.b, c.center, c.center) - c.radius, s.surface_id,
              c.surface_id);
      }
    }
    for (std::size_t i = 0; i < o.circles.size(); ++i) {
      for (std::size_t j = i + 1; j < o.circles.size(); ++j) {
        const OutlineCircle& a = o.circles[i];
        const OutlineCircle& b = o.circles[j];
        check((a.center - b.center).norm() - a.radius - b.radius, a.surface_id, b.surface_id);
      }
    }
  }
  EXPECT_GT(touching, 0) << "the walls of an outline touch each other";
}

TEST(WorldGenerator, SpawnsHaveClearanceAndAreEnclosed) {
  for (const World& w : generated().worlds) {
    const Outline outline = make_outline(w);
    for (std::size_t s = 0; s < w.spawns.size(); ++s) {
      const Eigen::Vector2d p(w.spawns[s].x, w.spawns[s].y);
      for_each_within(outline, p, 0.9, [&](const Proximity& q) {
        ADD_FAILURE() << w.name << " spawn " << s << " is " << q.distance << " m from a surface";
      });
      for (int deg = 0; deg < 360; deg += 3) {
        const double a = deg * M_PI / 180.0;
        EXPECT_TRUE(cast_ray(outline, p, {std::cos(a), std::sin(a)}, 30.0).has_value())
            << w.name << " spawn " << s << ": a ray at " << deg << " deg leaves the world";
      }
    }
    std::set<int> yaws;
    for (const Pose2& p : w.spawns) yaws.insert(static_cast<int>(std::lround(p.yaw * 180 / M_PI)));
    EXPECT_GE(yaws.size(), 2u) << w.name << ": spawn yaws are not random";
  }
}

// From a spawn, turned to where the free view is longest, the camera shows walls, floor and
// ceiling: the frame is not one colour.
TEST(WorldGenerator, CameraSeesTheWalls) {
  for (std::size_t i = 0; i < 5; ++i) {
    const World& w = generated().worlds[i];
    const Outline o = make_outline(w);
    Pose2 pose = w.spawns[0];
    double longest = 0.0;
    for (int deg = 0; deg < 360; deg += 5) {
      const double a = deg * M_PI / 180.0;
      const auto hit = cast_ray(o, {pose.x, pose.y}, {std::cos(a), std::sin(a)}, 30.0);
      ASSERT_TRUE(hit.has_value());
      if (hit->distance > longest) {
        longest = hit->distance;
        pose.yaw = a;
      }
    }
    CameraConfig cfg;
    cfg.width = 64;
    cfg.height = 48;
    Camera cam(w, o, cfg);
    std::vector<std::uint8_t> rgb(cam.bytes());
    cam.render(pose, rgb);
    double sum = 0.0, sum2 = 0.0;
    std::set<int> coarse;
    for (std::size_t k = 0; k < rgb.size(); k += 3) {
      const double l = (rgb[k] + rgb[k + 1] + rgb[k + 2]) / 3.0;
      sum += l;
      sum2 += l * l;
      coarse.insert((rgb[k] / 32) * 64 + (rgb[k + 1] / 32) * 8 + rgb[k + 2] / 32);
    }
    const double n = static_cast<double>(rgb.size() / 3);
    const double stddev = std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n)));
    EXPECT_GT(stddev, 3.0) << w.name << ": a flat frame";
    EXPECT_GE(coarse.size(), 3u) << w.name << ": fewer than three colours in the frame";
    EXPECT_GT(sum / n, 3.0) << w.name << ": a black frame";
  }
}

}  // namespace
}  // namespace bcnav::sim
