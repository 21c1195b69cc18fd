// Ray casts against the world outline: the geometry that the laser and the camera share.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "sim_backend/world/outline.hpp"
#include "tests/unit/sensors/sensor_test_worlds.hpp"

namespace bcnav::sim {
namespace {

using test::add_box;
using test::add_cylinder;
using test::add_wall;
using test::empty_world;

constexpr double kEps = 1e-9;

Eigen::Vector2d unit(double deg) {
  const double a = deg * std::numbers::pi / 180.0;
  return {std::cos(a), std::sin(a)};
}

TEST(OutlineRayCast, PerpendicularWallAtKnownDistance) {
  World w = empty_world();
  add_wall(w, {3.0, -2.0}, {3.0, 2.0});
  const Outline o = make_outline(w);
  const auto hit = cast_ray(o, {0.0, 0.0}, {1.0, 0.0}, 10.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance, 3.0, kEps);
  EXPECT_NEAR(hit->point.x(), 3.0, kEps);
  EXPECT_NEAR(hit->point.y(), 0.0, kEps);
  EXPECT_NEAR(hit->normal.x(), -1.0, kEps);
  EXPECT_NEAR(hit->normal.y(), 0.0, kEps);
  EXPECT_NEAR(hit->u_m, 2.0, kEps);  // 2 m from the wall's start point
  EXPECT_EQ(hit->surface_id, SurfaceIds::wall(0));
  EXPECT_DOUBLE_EQ(hit->height, 2.5);
}

TEST(OutlineRayCast, AngledRaysFollowTheCosineLaw) {
  World w = empty_world();
  add_wall(w, {3.0, -100.0}, {3.0, 100.0});
  const Outline o = make_outline(w);
  for (double deg : {-80.0, -60.0, -30.0, -10.0, 0.0, 15.0, 45.0, 70.0, 85.0}) {
    const auto hit = cast_ray(o, {0.0, 0.0}, unit(deg), 100.0);
    ASSERT_TRUE(hit) << deg;
    const double expected = 3.0 / std::cos(deg * std::numbers::pi / 180.0);
    EXPECT_NEAR(hit->distance, expected, 1e-9 * expected) << deg;
    EXPECT_NEAR(hit->point.x(), 3.0, 1e-9) << deg;
  }
  // Rays pointing away from the wall see nothing.
  EXPECT_FALSE(cast_ray(o, {0.0, 0.0}, unit(180.0), 100.0));
  EXPECT_FALSE(cast_ray(o, {0.0, 0.0}, unit(100.0), 100.0));
}

TEST(OutlineRayCast, ParallelAndCollinearRaysMiss) {
  World w = empty_world();
  add_wall(w, {1.0, 1.0}, {5.0, 1.0});
  const Outline o = make_outline(w);
  EXPECT_FALSE(cast_ray(o, {0.0, 0.0}, {1.0, 0.0}, 10.0));  // parallel, 1 m beside it
  EXPECT_FALSE(cast_ray(o, {0.0, 1.0}, {1.0, 0.0}, 10.0));  // collinear: grazing, no area
  EXPECT_FALSE(cast_ray(o, {0.0, 1.0}, {-1.0, 0.0}, 10.0));
}

TEST(OutlineRayCast, SegmentEndsAreInclusive) {
  World w = empty_world();
  add_wall(w, {2.0, 0.0}, {2.0, 1.0});
  const Outline o = make_outline(w);
  // Exactly through the end point (2, 1) at 45 degrees from (1, 0).
  const auto end_hit = cast_ray(o, {1.0, 0.0}, unit(45.0), 10.0);
  ASSERT_TRUE(end_hit);
  EXPECT_NEAR(end_hit->distance, std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(end_hit->u_m, 1.0, 1e-9);
  // Through the start point (2, 0).
  const auto start_hit = cast_ray(o, {0.0, 0.0}, {1.0, 0.0}, 10.0);
  ASSERT_TRUE(start_hit);
  EXPECT_NEAR(start_hit->distance, 2.0, 1e-12);
  EXPECT_NEAR(start_hit->u_m, 0.0, 1e-12);
  // Just past either end.
  EXPECT_FALSE(cast_ray(o, {0.0, 1.0 + 1e-6}, {1.0, 0.0}, 10.0));
  EXPECT_FALSE(cast_ray(o, {0.0, -1e-6}, {1.0, 0.0}, 10.0));
}

TEST(OutlineRayCast, MaxRangeIsInclusiveAndLimits) {
  World w = empty_world();
  add_wall(w, {4.0, -1.0}, {4.0, 1.0});
  const Outline o = make_outline(w);
  EXPECT_TRUE(cast_ray(o, {0.0, 0.0}, {1.0, 0.0}, 4.0));
  EXPECT_FALSE(cast_ray(o, {0.0, 0.0}, {1.0, 0.0}, 3.999));
}

TEST(OutlineRayCast, NearestOfSeveralWallsWins) {
  World w = empty_world();
  add_wall(w, {5.0, -1.0}, {5.0, 1.0});
  add_wall(w, {2.0, -1.0}, {2.0, 1.0});
  add_wall(w, {8.0, -1.0}, {8.0, 1.0});
  const Outline o = make_outline(w);
  const auto hit = cast_ray(o, {0.0, 0.0}, {1.0, 0.0}, 100.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance, 2.0, kEps);
  EXPECT_EQ(hit->surface_id, SurfaceIds::wall(1));

  std::vector<RayHit> hits;
  cast_ray_all(o, {0.0, 0.0}, {1.0, 0.0}, 100.0, hits);
  ASSERT_EQ(hits.size(), 3u);
  EXPECT_NEAR(hits[0].distance, 2.0, kEps);
  EXPECT_NEAR(hits[1].distance, 5.0, kEps);
  EXPECT_NEAR(hits[2].distance, 8.0, kEps);
}

TEST(OutlineRayCast, NormalsFaceTheRayFromEitherSide) {
  World w = empty_world();
  add_wall(w, {0.0, -2.0}, {0.0, 2.0});
  const Outline o = make_outline(w);
  for (double deg : {-50.0, 0.0, 30.0}) {
    const Eigen::Vector2d d = unit(deg);
    const auto from_left = cast_ray(o, {-1.0, 0.0}, d, 10.0);
    const auto from_right = cast_ray(o, {1.0, 0.0}, -d, 10.0);
    ASSERT_TRUE(from_left && from_right) << deg;
    EXPECT_LT(from_left->normal.dot(d), 0.0);
    EXPECT_LT(from_right->normal.dot(-d), 0.0);
    EXPECT_NEAR(from_left->normal.x(), -1.0, kEps);
    EXPECT_NEAR(from_right->normal.x(), 1.0, kEps);
    EXPECT_NEAR(from_left->normal.norm(), 1.0, kEps);
  }
}

TEST(OutlineRayCast, CircleEntryAndExit) {
  World w = empty_world();
  add_cylinder(w, {5.0, 0.0}, 1.0, 1.0);
  const Outline o = make_outline(w);
  const auto hit = cast_ray(o, {0.0, 0.0}, {1.0, 0.0}, 10.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance, 4.0, kEps);
  EXPECT_NEAR(hit->normal.x(), -1.0, kEps);
  EXPECT_EQ(hit->surface_id, SurfaceIds::cylinder(w, 0));

  // Off-centre: chord at y = 0.6 enters at x = 5 - 0.8.
  const auto off = cast_ray(o, {0.0, 0.6}, {1.0, 0.0}, 10.0);
  ASSERT_TRUE(off);
  EXPECT_NEAR(off->distance, 4.2, kEps);
  EXPECT_NEAR(off->normal.x(), -0.8, kEps);
  EXPECT_NEAR(off->normal.y(), 0.6, kEps);

  std::vector<RayHit> hits;
  cast_ray_all(o, {0.0, 0.0}, {1.0, 0.0}, 10.0, hits);
  ASSERT_EQ(hits.size(), 2u);
  EXPECT_NEAR(hits[0].distance, 4.0, kEps);
  EXPECT_NEAR(hits[1].distance, 6.0, kEps);
  EXPECT_LT(hits[1].normal.dot(Eigen::Vector2d(1.0, 0.0)), 0.0);  // exit seen from inside

  // Misses: beside the circle, and tangent.
  EXPECT_FALSE(cast_ray(o, {0.0, 1.5}, {1.0, 0.0}, 10.0));
  EXPECT_FALSE(cast_ray(o, {0.0, 1.0}, {1.0, 0.0}, 10.0));
}

TEST(OutlineRayCast, MinHeightSkipsALowBox) {
  World w = empty_world();
  add_wall(w, {6.0, -3.0}, {6.0, 3.0}, 2.5);
  add_box(w, {3.0, 0.0}, {1.0, 1.0}, 0.2);
  add_cylinder(w, {0.0, 3.0}, 0.5, 0.2);
  add_wall(w, {-3.0, -3.0}, {3.0, -3.0}, 0.25);
  const Outline o = make_outline(w);
  const auto low = cast_ray(o, {0.0, 0.0}, {1.0, 0.0}, 10.0, 0.0);
  ASSERT_TRUE(low);
  EXPECT_NEAR(low->distance, 2.5, kEps);  // the box's near face at x = 2.5
  EXPECT_EQ(low->surface_id, SurfaceIds::box(w, 0));
  EXPECT_FALSE(o.segments[1].solid);  // the low wall
  EXPECT_TRUE(o.segments[2].solid);   // the box's first side
  const auto high = cast_ray(o, {0.0, 0.0}, {1.0, 0.0}, 10.0, 0.3);
  ASSERT_TRUE(high);
  EXPECT_NEAR(high->distance, 6.0, kEps);
  EXPECT_EQ(high->surface_id, SurfaceIds::wall(0));
  EXPECT_TRUE(cast_ray(o, {0.0, 0.0}, {0.0, 1.0}, 10.0, 0.1));
  EXPECT_FALSE(cast_ray(o, {0.0, 0.0}, {0.0, 1.0}, 10.0, 0.3));
  EXPECT_FALSE(cast_ray(o, {0.0, 0.0}, {0.0, -1.0}, 10.0, 0.3));  // a 0.25 m wall
  EXPECT_TRUE(cast_ray(o, {0.0, 0.0}, {0.0, -1.0}, 10.0, 0.25));  // as tall as the plane

  // cast_ray_all ignores heights: the camera decides what it sees over.
  std::vector<RayHit> hits;
  cast_ray_all(o, {0.0, 0.0}, {1.0, 0.0}, 10.0, hits);
  ASSERT_EQ(hits.size(), 3u);
  EXPECT_NEAR(hits[0].distance, 2.5, kEps);
  EXPECT_NEAR(hits[1].distance, 3.5, kEps);
  EXPECT_NEAR(hits[2].distance, 6.0, kEps);
}

TEST(OutlineRayCast, RotatedBoxSides) {
  World w = empty_world();
  add_box(w, {4.0, 0.0}, {std::sqrt(2.0), std::sqrt(2.0)}, 1.0, std::numbers::pi / 4.0);
  const Outline o = make_outline(w);
  ASSERT_EQ(o.segments.size(), 4u);
  // A diamond with corners at x = 3 and x = 5: the axis ray enters at the corner.
  const auto hit = cast_ray(o, {0.0, 0.0}, {1.0, 0.0}, 10.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance, 3.0, 1e-9);
  const auto side = cast_ray(o, {0.0, 0.5}, {1.0, 0.0}, 10.0);
  ASSERT_TRUE(side);
  EXPECT_NEAR(side->distance, 3.5, 1e-9);
  EXPECT_NEAR(std::abs(side->normal.x()), std::sqrt(0.5), 1e-9);
  EXPECT_LT(side->normal.x(), 0.0);
}

}  // namespace
}  // namespace bcnav::sim

namespace bcnav::sim {
namespace {

// A ray aimed exactly at a corner where two walls meet must not slip between them: with
// rounding, one wall can see the crossing at s = -1e-17 and the other at s = 1 + 1e-17.
TEST(OutlineRayCast, RaysIntoCornersDoNotLeak) {
  World w = test::empty_world();
  test::add_wall(w, {0.0, 0.0}, {12.0, 0.0});
  test::add_wall(w, {12.0, 0.0}, {12.0, 10.0});
  test::add_wall(w, {12.0, 10.0}, {0.0, 10.0});
  test::add_wall(w, {0.0, 10.0}, {0.0, 0.0});
  const Outline o = make_outline(w);
  const double s = std::sqrt(0.5);
  for (double p : {0.3, 1.2, 1.5, 2.7, 4.4}) {
    const auto hit = cast_ray(o, {p, p}, {-s, -s}, 100.0);
    ASSERT_TRUE(hit) << "from (" << p << ", " << p << ")";
    EXPECT_NEAR(hit->distance, p * std::sqrt(2.0), 1e-9);
    const auto hit2 = cast_ray(o, {12.0 - p, 10.0 - p}, {s, s}, 100.0);
    ASSERT_TRUE(hit2) << "from (" << 12.0 - p << ", " << 10.0 - p << ")";
    EXPECT_NEAR(hit2->distance, p * std::sqrt(2.0), 1e-9);
  }
  // The laser's ray 180 of 360 from a robot at (1.2, 1.2) facing 45 degrees: cos and sin of
  // pi/4 differ in the last bit, so the ray passes a hair beside the corner.
  for (double p : {0.3, 1.2, 1.5, 2.7, 4.4}) {
    for (double yaw : {std::numbers::pi / 4.0, 5.0 * std::numbers::pi / 4.0}) {
      const Eigen::Vector2d d(-std::cos(yaw), -std::sin(yaw));
      const Eigen::Vector2d from =
          yaw < 1.0 ? Eigen::Vector2d(p, p) : Eigen::Vector2d(12.0 - p, 10.0 - p);
      const auto hit = cast_ray(o, from, d, 100.0);
      ASSERT_TRUE(hit) << "from (" << from.x() << ", " << from.y() << ")";
      EXPECT_NEAR(hit->distance, p * std::sqrt(2.0), 1e-9);
    }
  }
}

}  // namespace
}  // namespace bcnav::sim
