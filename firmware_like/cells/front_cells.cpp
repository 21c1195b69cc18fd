#include "firmware_like/cells/front_cells.hpp"

#include <cmath>
#include <cstddef>

#include "firmware_like/cells/angles.hpp"
#include "firmware_like/cells/boundary.hpp"

namespace bcnav::fw::cells {

bool is_front_cell(int t, int d, double half_angle_rad) {
  return std::abs(wrap_pi(cell_direction(t, d))) <= half_angle_rad + 1e-9;
}

std::vector<float> front_cell_weights(CellKind kind, double rear_weight, double half_angle_rad) {
  const int d = cell_count(kind);
  std::vector<float> w(static_cast<std::size_t>(d));
  for (int t = 0; t < d; ++t) {
    w[static_cast<std::size_t>(t)] =
        is_front_cell(t, d, half_angle_rad) ? 1.0f : static_cast<float>(rear_weight);
  }
  return w;
}

}  // namespace bcnav::fw::cells
