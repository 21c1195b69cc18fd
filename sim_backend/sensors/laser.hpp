// 360 degree planar laser scanner, ray cast against the world outline.
#pragma once

#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "sim_backend/sensors/gaussian.hpp"
#include "sim_backend/world/outline.hpp"

namespace bcnav::sim {

struct LaserConfig {
  int rays = 24;  // evenly spaced over 360 deg; ray 0 straight ahead, CCW
  double range_min_m = 0.05;
  double range_max_m = 10.0;  // a ray without return reads exactly range_max_m
  double noise_std_m = 0.0;   // Gaussian noise on each range; 0 = exact against the geometry
  double height_m = 0.3;      // scan plane height; lower obstacles are not seen
  double forward_m = 0.0;     // mounting offset ahead of the robot centre
  std::uint32_t seed = 1;
};

class Laser {
 public:
  Laser(const Outline& outline, const LaserConfig& config);

  // Fills ranges[0..rays) for a robot at `pose`. ranges.size() must be >= rays.
  void scan(const Pose2& pose, std::span<float> ranges);

  const LaserConfig& config() const { return config_; }
  double angle_increment() const;

 private:
  const Outline& outline_;
  LaserConfig config_;
  std::mt19937 rng_;
  BoxMuller gauss_;
  std::vector<Eigen::Vector2d> dirs_;  // ray directions in the robot frame, set up once
};

}  // namespace bcnav::sim
