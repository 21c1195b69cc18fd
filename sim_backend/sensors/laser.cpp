#include "sim_backend/sensors/laser.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace bcnav::sim {

Laser::Laser(const Outline& outline, const LaserConfig& config)
    : outline_(outline), config_(config), rng_(config.seed) {
  if (config_.rays <= 0) {
    throw std::invalid_argument("laser: rays must be positive, got " +
                                std::to_string(config_.rays));
  }
  if (!(config_.range_max_m > 0.0) || !(config_.range_min_m >= 0.0) ||
      config_.range_min_m > config_.range_max_m) {
    throw std::invalid_argument("laser: need 0 <= range_min_m <= range_max_m, range_max_m > 0");
  }
  if (!(config_.noise_std_m >= 0.0)) {
    throw std::invalid_argument("laser: noise_std_m must be >= 0");
  }
  dirs_.reserve(static_cast<std::size_t>(config_.rays));
  const double inc = angle_increment();
  for (int i = 0; i < config_.rays; ++i) {
    const double a = inc * i;
    dirs_.emplace_back(std::cos(a), std::sin(a));
  }
  // Exact axis directions for the rays that fall on them, so that a scan of an axis-aligned
  // room reads exact distances without a 1e-17 sideways component.
  for (Eigen::Vector2d& d : dirs_) {
    for (int c = 0; c < 2; ++c) {
      if (std::abs(d[c]) < 1e-15) {
        d[c] = 0.0;
      }
    }
  }
}

double Laser::angle_increment() const {
  return 2.0 * std::numbers::pi / static_cast<double>(config_.rays);
}

void Laser::scan(const Pose2& pose, std::span<float> ranges) {
  const std::size_t n = dirs_.size();
  if (ranges.size() < n) {
    throw std::invalid_argument("laser: ranges has " + std::to_string(ranges.size()) +
                                " elements, need " + std::to_string(n));
  }
  const double c = std::cos(pose.yaw);
  const double s = std::sin(pose.yaw);
  const Eigen::Vector2d origin(pose.x + config_.forward_m * c, pose.y + config_.forward_m * s);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& d = dirs_[i];
    const Eigen::Vector2d dir(c * d.x() - s * d.y(), s * d.x() + c * d.y());
    const std::optional<RayHit> hit =
        cast_ray(outline_, origin, dir, config_.range_max_m, config_.height_m);
    double r = config_.range_max_m;
    if (hit) {
      r = hit->distance;
      if (config_.noise_std_m > 0.0) {
        r += config_.noise_std_m * gauss_(rng_);
      }
      r = std::clamp(r, config_.range_min_m, config_.range_max_m);
    }
    ranges[i] = static_cast<float>(r);
  }
}

}  // namespace bcnav::sim
