#include "firmware_like/nav/scan_geometry.hpp"

#include <cmath>
#include <cstddef>
#include <limits>

#include "firmware_like/cells/angles.hpp"

namespace bcnav::fw::nav {
namespace {

float trusted(float r) {
  return (std::isnan(r) || r < 0.0f) ? 0.0f : r;
}

template <typename F>
void for_each_ray_within(const cells::ScanView& scan, double center, double half, F&& f) {
  const double a0 = static_cast<double>(scan.angle_min_rad);
  const double inc = static_cast<double>(scan.angle_increment_rad);
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double a = a0 + static_cast<double>(i) * inc;
    if (std::abs(cells::wrap_pi(a - center)) <= half + 1e-6) {
      f(trusted(scan.ranges[i]));
    }
  }
}

}  // namespace

float min_range_within(const cells::ScanView& scan, double center_rad, double half_angle_rad) {
  float m = std::numeric_limits<float>::quiet_NaN();
  for_each_ray_within(scan, center_rad, half_angle_rad, [&m](float r) {
    if (std::isnan(m) || r < m) {
      m = r;
    }
  });
  return m;
}

double mean_range_within(const cells::ScanView& scan, double center_rad, double half_angle_rad) {
  double sum = 0.0;
  int n = 0;
  for_each_ray_within(scan, center_rad, half_angle_rad, [&](float r) {
    sum += std::isfinite(r) ? static_cast<double>(r) : static_cast<double>(scan.range_max_m);
    ++n;
  });
  return n > 0 ? sum / n : 0.0;
}

}  // namespace bcnav::fw::nav
