// Which boundary cells lie ahead, the one rule for the policies that read them, the results
// that score them ("front MSE") and the training that weights them: the camera looks ahead, so
// only these cells can be learned from its images.
#pragma once

#include <vector>

#include "firmware_like/cells/cell_kind.hpp"

namespace bcnav::fw::cells {

// Whether cell t of d lies within +-half_angle of straight ahead (1e-9 rad tolerance).
bool is_front_cell(int t, int d, double half_angle_rad);

// A training loss weight per cell of `kind`: 1 for the cells within +-half_angle of ahead,
// rear_weight for the others.
std::vector<float> front_cell_weights(CellKind kind, double rear_weight, double half_angle_rad);

}  // namespace bcnav::fw::cells
