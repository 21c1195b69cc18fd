// One tick's label: the cells of the configured kind from the scan (boundary) or the pose
// (head direction, grid). This is the target the CNN learns and the oracle a policy can drive on.
#pragma once

#include <span>

#include "firmware_like/cells/boundary.hpp"
#include "firmware_like/cells/cell_kind.hpp"
#include "firmware_like/cells/scan_view.hpp"

namespace bcnav::fw::cells {

struct LabelConfig {
  CellKind kind = CellKind::kB8;
  float k = kDefaultK;
  RangeSampling sampling = RangeSampling::kRay;
};

// Fills out[0..cell_count(kind)). false (out untouched) when out is too small, the kind is not
// a valid value, or the scan is empty or malformed (the tick has no sensor data; this holds for
// every kind, so a label never comes from a tick the input monitor would reject).
bool compute_labels(const LabelConfig& config, const ScanView& scan, double x_m, double y_m,
                    double yaw_rad, std::span<float> out);

}  // namespace bcnav::fw::cells
