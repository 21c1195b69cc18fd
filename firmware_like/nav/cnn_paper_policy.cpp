#include "firmware_like/nav/cnn_paper_policy.hpp"

#include <cmath>
#include <cstddef>

#include "firmware_like/cells/angles.hpp"
#include "firmware_like/cells/boundary.hpp"
#include "firmware_like/cells/front_cells.hpp"

namespace bcnav::fw::nav {

CnnPaperPolicy::CnnPaperPolicy(const CnnPaperPolicyConfig& config)
    : config_(config), motion_(config.forward_mps, config.turn_rps, config.seed) {}

Twist CnnPaperPolicy::step(std::span<const float> activations, double /*dt_s*/) {
  const int d = static_cast<int>(activations.size());
  double all = 0.0;
  double front = 0.0;
  int n_front = 0;
  for (int t = 0; t < d; ++t) {
    const double a = static_cast<double>(activations[static_cast<std::size_t>(t)]);
    all += a;
    if (cells::is_front_cell(t, d, config_.front_cells_half_angle_rad)) {
      front += a;
      ++n_front;
    }
  }
  // NaN anywhere makes the comparison false; `!(front <= all)` turns that into blocked.
  blocked_ = d == 0 || n_front == 0 || !(front / n_front <= all / d);
  return motion_.step(blocked_);
}

}  // namespace bcnav::fw::nav
