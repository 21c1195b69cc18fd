// The laser: exact ranges against known geometry, no-return handling, noise statistics.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "sim_backend/sensors/laser.hpp"
#include "tests/unit/sensors/sensor_test_worlds.hpp"

namespace bcnav::sim {
namespace {

using test::add_box;
using test::add_wall;
using test::empty_world;
using test::square_room;

constexpr double kPi = std::numbers::pi;

std::vector<float> scan_once(const Outline& o, const LaserConfig& cfg, const Pose2& pose) {
  Laser laser(o, cfg);
  std::vector<float> r(static_cast<std::size_t>(cfg.rays));
  laser.scan(pose, r);
  return r;
}

TEST(Laser, SquareRoomFromTheCentre) {
  const World w = square_room(4.0);
  const Outline o = make_outline(w);
  LaserConfig cfg;
  cfg.rays = 8;
  cfg.forward_m = 0.0;
  const auto r = scan_once(o, cfg, {0.0, 0.0, 0.0});
  for (int i = 0; i < 8; ++i) {
    const float expected = (i % 2 == 0) ? 2.0f : static_cast<float>(2.0 * std::sqrt(2.0));
    EXPECT_FLOAT_EQ(r[i], expected) << "ray " << i;
  }
}

TEST(Laser, MountingOffsetAndRayOrderCounterClockwise) {
  const World w = square_room(4.0);
  const Outline o = make_outline(w);
  LaserConfig cfg;
  cfg.rays = 4;
  cfg.forward_m = 0.1;
  // Robot at (0.5, -0.3) facing East: the scanner sits at (0.6, -0.3).
  auto r = scan_once(o, cfg, {0.5, -0.3, 0.0});
  EXPECT_FLOAT_EQ(r[0], 1.4f);  // ahead: East wall at x = 2
  EXPECT_FLOAT_EQ(r[1], 2.3f);  // left: North wall at y = 2
  EXPECT_FLOAT_EQ(r[2], 2.6f);  // behind: West wall at x = -2
  EXPECT_FLOAT_EQ(r[3], 1.7f);  // right: South wall at y = -2
  // Facing North: ray 0 reads the North wall, ray 1 (left) the West wall.
  r = scan_once(o, cfg, {0.5, -0.3, kPi / 2.0});
  EXPECT_NEAR(r[0], 2.2f, 1e-5);
  EXPECT_NEAR(r[1], 2.5f, 1e-5);
  EXPECT_NEAR(r[2], 1.8f, 1e-5);
  EXPECT_NEAR(r[3], 1.5f, 1e-5);
}

TEST(Laser, AngleIncrementAndArbitraryRayCounts) {
  const World w = square_room(6.0);
  const Outline o = make_outline(w);
  for (int rays : {12, 24, 360, 1440}) {
    LaserConfig cfg;
    cfg.rays = rays;
    cfg.forward_m = 0.0;
    Laser laser(o, cfg);
    EXPECT_NEAR(laser.angle_increment(), 2.0 * kPi / rays, 1e-15);
    std::vector<float> r(static_cast<std::size_t>(rays));
    laser.scan({0.0, 0.0, 0.3}, r);
    for (int i = 0; i < rays; ++i) {
      // Distance to the square's boundary along the world bearing 0.3 + i * inc.
      const double a = 0.3 + i * laser.angle_increment();
      const double expected = 3.0 / std::max(std::abs(std::cos(a)), std::abs(std::sin(a)));
      ASSERT_NEAR(r[i], expected, 1e-5 * expected) << rays << " rays, ray " << i;
    }
  }
}

TEST(Laser, NoReturnReadsExactlyRangeMax) {
  World w = empty_world();
  add_wall(w, {-1.0, -1.0}, {-1.0, 1.0});  // behind the robot only
  add_wall(w, {0.0, 20.0}, {1.0, 20.0});   // to the left, beyond the range
  const Outline o = make_outline(w);
  LaserConfig cfg;
  cfg.rays = 4;
  cfg.range_max_m = 8.0;
  cfg.forward_m = 0.0;
  cfg.noise_std_m = 0.1;  // no return is reported as range_max even with noise
  const auto r = scan_once(o, cfg, {0.0, 0.0, 0.0});
  EXPECT_EQ(r[0], 8.0f);
  EXPECT_EQ(r[1], 8.0f);
  EXPECT_EQ(r[3], 8.0f);
  EXPECT_NEAR(r[2], 1.0f, 0.6f);
}

TEST(Laser, ClampsToRangeMin) {
  const World w = square_room(4.0);
  const Outline o = make_outline(w);
  LaserConfig cfg;
  cfg.rays = 4;
  cfg.range_min_m = 0.1;
  cfg.forward_m = 0.0;
  const auto r = scan_once(o, cfg, {1.97, 0.0, 0.0});
  EXPECT_FLOAT_EQ(r[0], 0.1f);
  EXPECT_FLOAT_EQ(r[2], 3.97f);
}

TEST(Laser, ScanPlaneIgnoresLowObstacles) {
  World w = square_room(10.0);
  add_box(w, {2.0, 0.0}, {0.5, 0.5}, 0.2);  // below the 0.3 m plane
  add_box(w, {0.0, 2.0}, {0.5, 0.5}, 0.5);  // above it
  test::add_cylinder(w, {-2.0, 0.0}, 0.25, 1.0);
  const Outline o = make_outline(w);
  LaserConfig cfg;
  cfg.rays = 4;
  cfg.height_m = 0.3;
  cfg.forward_m = 0.0;
  const auto r = scan_once(o, cfg, {0.0, 0.0, 0.0});
  EXPECT_FLOAT_EQ(r[0], 5.0f);
  EXPECT_FLOAT_EQ(r[1], 1.75f);
  EXPECT_FLOAT_EQ(r[2], 1.75f);
  EXPECT_FLOAT_EQ(r[3], 5.0f);
}

TEST(Laser, NoiseHasTheConfiguredStdAndIsReproducible) {
  const World w = square_room(4.0);
  const Outline o = make_outline(w);
  LaserConfig cfg;
  cfg.rays = 360;
  cfg.forward_m = 0.0;
  cfg.noise_std_m = 0.05;
  cfg.seed = 42;
  LaserConfig exact_cfg = cfg;
  exact_cfg.noise_std_m = 0.0;
  const auto exact = scan_once(o, exact_cfg, {0.2, 0.1, 0.0});

  Laser a(o, cfg);
  Laser b(o, cfg);
  LaserConfig other_cfg = cfg;
  other_cfg.seed = 43;
  Laser c(o, other_cfg);
  std::vector<float> ra(360), rb(360), rc(360);
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  bool any_differs = false;
  for (int scan = 0; scan < 100; ++scan) {
    a.scan({0.2, 0.1, 0.0}, ra);
    b.scan({0.2, 0.1, 0.0}, rb);
    c.scan({0.2, 0.1, 0.0}, rc);
    ASSERT_EQ(ra, rb) << "same seed, scan " << scan;
    if (ra != rc) {
      any_differs = true;
    }
    for (int i = 0; i < 360; ++i) {
      const double e = static_cast<double>(ra[i]) - exact[i];
      sum += e;
      sum2 += e * e;
      ++n;
    }
  }
  EXPECT_TRUE(any_differs);
  const double mean = sum / n;
  const double std = std::sqrt(sum2 / n - mean * mean);
  // 36,000 samples: the mean is within 4 standard errors, the std within 3 %.
  EXPECT_NEAR(mean, 0.0, 4.0 * 0.05 / std::sqrt(static_cast<double>(n)));
  EXPECT_NEAR(std, 0.05, 0.0015);
}

TEST(Laser, RejectsBadConfigAndShortBuffers) {
  const World w = square_room(4.0);
  const Outline o = make_outline(w);
  LaserConfig cfg;
  cfg.rays = 0;
  EXPECT_THROW(Laser(o, cfg), std::invalid_argument);
  cfg.rays = 8;
  cfg.range_min_m = 5.0;
  cfg.range_max_m = 1.0;
  EXPECT_THROW(Laser(o, cfg), std::invalid_argument);
  cfg = LaserConfig{};
  Laser laser(o, cfg);
  std::vector<float> r(static_cast<std::size_t>(cfg.rays - 1));
  EXPECT_THROW(laser.scan({}, r), std::invalid_argument);
}

}  // namespace
}  // namespace bcnav::sim
