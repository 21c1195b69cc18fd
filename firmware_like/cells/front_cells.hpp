// Which boundary cells lie ahead, the one rule for the policies that read them, the results
// that score them ("front MSE") and the training that weights them: the camera looks ahead, so
// only these cells can be learned from its images.
#pragma once

#include <numbers>
#include <vector>

#include "firmware_like/cells/cell_kind.hpp"

namespace bcnav::fw::cells {

// The front cells of the paper (within +-45 degrees of ahead; the camera sees +-28): what its
// policy compares with the mean, what the results call the front MSE, what --rear-weight spares.
inline constexpr double kFrontHalfAngleRad = std::numbers::pi / 4.0;

// Whether cell t of d lies within +-half_angle of straight ahead (1e-9 rad tolerance).
bool is_front_cell(int t, int d, double half_angle_rad);

// A training loss weight per cell of `kind`: 1 for the cells within +-half_angle of ahead,
// rear_weight for the others.
std::vector<float> front_cell_weights(CellKind kind, double rear_weight,
                                      double half_angle_rad = kFrontHalfAngleRad);

}  // namespace bcnav::fw::cells
