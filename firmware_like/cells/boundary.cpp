#include "firmware_like/cells/boundary.hpp"

#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>

#include "firmware_like/cells/angles.hpp"

namespace bcnav::fw::cells {
namespace {

// A NaN ray is treated as "no return" and a negative one as touching, so that one bad sample
// neither invents nor hides a wall beyond what the input monitor reports anyway.
float clean_range(float r, float range_max) {
  if (std::isnan(r)) {
    return (range_max > 0.0f && std::isfinite(range_max)) ? range_max
                                                          : std::numeric_limits<float>::infinity();
  }
  return r < 0.0f ? 0.0f : r;
}

double ray_angle(const ScanView& scan, std::size_t i) {
  return static_cast<double>(scan.angle_min_rad) +
         static_cast<double>(i) * static_cast<double>(scan.angle_increment_rad);
}

// The ray nearest in angle to `direction`. Scans need not cover the full circle, so the two
// rays bracketing the direction are compared by wrapped angular distance, and beyond the last
// ray the last and the first are (they bracket the gap that closes the circle).
std::size_t nearest_ray(const ScanView& scan, double direction) {
  const std::size_t n = scan.ranges.size();
  const double inc = static_cast<double>(scan.angle_increment_rad);
  const double j = wrap_two_pi(direction - static_cast<double>(scan.angle_min_rad)) / inc;
  std::size_t lo = 0;
  std::size_t hi = 0;
  if (j >= static_cast<double>(n - 1)) {
    lo = n - 1;
    hi = 0;
  } else {
    lo = static_cast<std::size_t>(std::floor(j));
    hi = lo + 1 < n ? lo + 1 : lo;
  }
  const double dlo = std::abs(wrap_pi(ray_angle(scan, lo) - direction));
  const double dhi = std::abs(wrap_pi(ray_angle(scan, hi) - direction));
  return dhi < dlo ? hi : lo;  // a tie goes to the lower index, deterministically
}

bool usable(const ScanView& scan, int d, std::span<float> out) {
  return d > 0 && out.size() >= static_cast<std::size_t>(d) && !scan.ranges.empty() &&
         std::isfinite(scan.angle_increment_rad) && scan.angle_increment_rad > 0.0f &&
         std::isfinite(scan.angle_min_rad);
}

}  // namespace

float boundary_activation(float distance_m, float k) {
  if (std::isnan(distance_m) || distance_m <= std::sqrt(k)) {
    return 1.0f;
  }
  return k / (distance_m * distance_m);
}

double cell_direction(int t, int d) {
  return wrap_two_pi(static_cast<double>(t) * kTwoPi / static_cast<double>(d));
}

bool cell_distances(const ScanView& scan, int d, RangeSampling sampling, std::span<float> out) {
  if (!usable(scan, d, out)) {
    return false;
  }
  const auto cells = static_cast<std::size_t>(d);
  if (sampling == RangeSampling::kSectorMin) {
    for (std::size_t t = 0; t < cells; ++t) {
      out[t] = std::numeric_limits<float>::quiet_NaN();  // "no ray yet"
    }
    const double width = kTwoPi / static_cast<double>(d);
    for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
      // Sector t is [a_t - width/2, a_t + width/2): shift by half a width so cell 0's sector
      // starts at 0. The bias (1e-6 of a sector, above the rounding of float ray angles) puts a
      // ray on a boundary into the upper sector (half-open: each ray belongs to one cell).
      const double rel = wrap_two_pi(ray_angle(scan, i) + 0.5 * width) / width;
      auto t = static_cast<std::size_t>(std::floor(rel + 1e-6));
      if (t >= cells) {
        t = 0;  // wrapped past 2*pi
      }
      const float r = clean_range(scan.ranges[i], scan.range_max_m);
      if (std::isnan(out[t]) || r < out[t]) {
        out[t] = r;
      }
    }
    for (std::size_t t = 0; t < cells; ++t) {
      if (std::isnan(out[t])) {  // a scan sparser than the cells: no ray in this sector
        const std::size_t i = nearest_ray(scan, cell_direction(static_cast<int>(t), d));
        out[t] = clean_range(scan.ranges[i], scan.range_max_m);
      }
    }
    return true;
  }
  for (std::size_t t = 0; t < cells; ++t) {
    const std::size_t i = nearest_ray(scan, cell_direction(static_cast<int>(t), d));
    out[t] = clean_range(scan.ranges[i], scan.range_max_m);
  }
  return true;
}

bool boundary_cells(const ScanView& scan, int d, float k, RangeSampling sampling,
                    std::span<float> out) {
  if (!cell_distances(scan, d, sampling, out)) {
    return false;
  }
  for (std::size_t t = 0; t < static_cast<std::size_t>(d); ++t) {
    out[t] = boundary_activation(out[t], k);
  }
  return true;
}

}  // namespace bcnav::fw::cells
