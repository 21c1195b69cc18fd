#include "firmware_like/cells/labels.hpp"

#include <cmath>
#include <cstddef>

#include "firmware_like/cells/place.hpp"

namespace bcnav::fw::cells {

bool compute_labels(const LabelConfig& config, const ScanView& scan, double x_m, double y_m,
                    double yaw_rad, std::span<float> out) {
  const int n = cell_count(config.kind);
  if (n <= 0 || out.size() < static_cast<std::size_t>(n) || scan.ranges.empty() ||
      !(scan.angle_increment_rad > 0.0f) || !std::isfinite(scan.angle_increment_rad)) {
    return false;
  }
  switch (config.kind) {
    case CellKind::kB8:
    case CellKind::kB12:
    case CellKind::kB24:
      return boundary_cells(scan, n, config.k, config.sampling, out);
    case CellKind::kHd12:
      return head_direction_cells(yaw_rad, out);
    case CellKind::kG24:
      return grid_cells(x_m, y_m, out);
  }
  return false;
}

}  // namespace bcnav::fw::cells
