#include "firmware_like/nav/laser_policy.hpp"

#include "firmware_like/nav/scan_geometry.hpp"

namespace bcnav::fw::nav {

LaserPolicy::LaserPolicy(const LaserPolicyConfig& config)
    : config_(config), motion_(config.forward_mps, config.turn_rps, config.seed) {}

Twist LaserPolicy::step(const cells::ScanView& scan, double /*dt_s*/) {
  front_range_m_ = min_range_within(scan, 0.0, config_.front_half_angle_rad);
  // An empty window (NaN: no ray in the cone) is blocked too: no evidence of a clear path.
  blocked_ = !(static_cast<double>(front_range_m_) >= config_.blocked_range_m);
  return motion_.step(blocked_);
}

}  // namespace bcnav::fw::nav
