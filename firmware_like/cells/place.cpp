#include "firmware_like/cells/place.hpp"

#include <cmath>
#include <cstddef>
#include <numbers>

#include "firmware_like/cells/cell_kind.hpp"

namespace bcnav::fw::cells {

bool head_direction_cells(double yaw_rad, std::span<float> out) {
  if (out.size() < static_cast<std::size_t>(kHeadDirectionCells)) {
    return false;
  }
  for (int t = 0; t < kHeadDirectionCells; ++t) {
    const double a = static_cast<double>(t) * 2.0 * std::numbers::pi / kHeadDirectionCells;
    out[static_cast<std::size_t>(t)] = static_cast<float>((std::cos(yaw_rad - a) + 1.0) / 2.0);
  }
  return true;
}

bool grid_cells(double x_m, double y_m, std::span<float> out) {
  if (out.size() < static_cast<std::size_t>(kGridCells)) {
    return false;
  }
  for (int t = 0; t < kGridCells; ++t) {
    const double period = 0.3 + static_cast<double>(t) * 0.7 / kGridCells;
    const double phase = static_cast<double>(t) * std::numbers::pi / 4.0;
    const double w = 2.0 * std::numbers::pi / period;
    out[static_cast<std::size_t>(t)] =
        static_cast<float>(0.5 * std::sin(phase + w * x_m) * std::sin(phase + w * y_m) + 0.5);
  }
  return true;
}

}  // namespace bcnav::fw::cells
