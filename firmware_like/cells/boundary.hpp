// Boundary cells (the paper's B_t): cell t of d looks along a_t = t * 2*pi / d (cell 0 straight
// ahead, counter-clockwise) and fires F(L) = 1 if L <= sqrt(k), else k / L^2, where L is the
// distance to the boundary in that direction, read from the laser.
#pragma once

#include <span>

#include "firmware_like/cells/cell_kind.hpp"
#include "firmware_like/cells/scan_view.hpp"

namespace bcnav::fw::cells {

inline constexpr float kDefaultK = 4.0f;  // the authors' k: saturated within 2 m

// F(L). A NaN distance reads as 1 (near): reading it as 0 would hide a fault as open space.
float boundary_activation(float distance_m, float k = kDefaultK);

// The direction of cell t of d, radians counter-clockwise from straight ahead, in [0, 2*pi).
double cell_direction(int t, int d);

// L for each of d cells into out[0..d). false (out untouched) when d <= 0, out.size() < d, the
// scan is empty or its increment is not a positive finite number.
// A range that is NaN reads as range_max (no return); a negative one as 0.
bool cell_distances(const ScanView& scan, int d, RangeSampling sampling, std::span<float> out);

// F(L) for each of d cells into out[0..d); false as cell_distances.
bool boundary_cells(const ScanView& scan, int d, float k, RangeSampling sampling,
                    std::span<float> out);

}  // namespace bcnav::fw::cells
