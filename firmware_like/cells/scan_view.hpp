// A non-owning view of one planar scan, the only form in which cells and nav read the laser,
// so that tests can hand in a plain array and the controller a hal::ScanData without a copy.
#pragma once

#include <algorithm>
#include <cstddef>
#include <span>

#include "hal/types.hpp"

namespace bcnav::fw::cells {

// Ray i points at angle_min_rad + i * angle_increment_rad, counter-clockwise from straight
// ahead. range_max_m is what a ray without a return reads.
struct ScanView {
  std::span<const float> ranges;
  float angle_min_rad = 0.0f;
  float angle_increment_rad = 0.0f;
  float range_max_m = 0.0f;
};

// The first `count` rays of the sample (clamped to the array, since count comes off the wire).
inline ScanView view_of(const hal::ScanData& scan) {
  const std::size_t n = std::min<std::size_t>(scan.count, scan.ranges_m.size());
  return ScanView{std::span<const float>(scan.ranges_m.data(), n), scan.angle_min_rad,
                  scan.angle_increment_rad, scan.range_max_m};
}

}  // namespace bcnav::fw::cells
