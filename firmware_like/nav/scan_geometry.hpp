// What the policies ask of a scan: the nearest return and the mean range inside an angular
// window. A NaN or negative ray reads as 0 here (an obstacle at the robot): a policy must never
// drive on a reading it cannot trust.
#pragma once

#include "firmware_like/cells/scan_view.hpp"

namespace bcnav::fw::nav {

// Minimum range over the rays whose angle lies within center +- half_angle (inclusive, with a
// 1e-6 rad tolerance, above the rounding of float ray angles, so that a ray exactly on the edge
// counts). NaN when no ray lies there, so that `range >= limit` reads an empty window as blocked.
float min_range_within(const cells::ScanView& scan, double center_rad, double half_angle_rad);

// Mean range over the same rays (rays without return count as range_max); 0 when none.
double mean_range_within(const cells::ScanView& scan, double center_rad, double half_angle_rad);

}  // namespace bcnav::fw::nav
