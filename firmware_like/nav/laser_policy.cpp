#include "firmware_like/nav/laser_policy.hpp"

#include "firmware_like/nav/scan_geometry.hpp"

namespace bcnav::fw::nav {

namespace {

// The approach draws come from their own stream: the turn directions stay the plain rule's.
constexpr std::uint64_t kApproachStream = 0xA5A5'0F0F'3C3C'9696ull;

}  // namespace

LaserPolicy::LaserPolicy(const LaserPolicyConfig& config)
    : config_(config),
      motion_(config.forward_mps, config.turn_rps, config.seed),
      approach_rng_(config.seed ^ kApproachStream) {
  draw_leg();
}

void LaserPolicy::draw_leg() {
  const double lo = config_.approach_min_m;
  if (!(lo > 0.0) || lo >= config_.blocked_range_m) {
    leg_range_m_ = config_.blocked_range_m;
    return;
  }
  // The top 53 bits as a double in [0, 1).
  const double u = static_cast<double>(approach_rng_.next() >> 11) * 0x1.0p-53;
  leg_range_m_ = lo + u * (config_.blocked_range_m - lo);
}

Twist LaserPolicy::step(const cells::ScanView& scan, double /*dt_s*/) {
  front_range_m_ = min_range_within(scan, 0.0, config_.front_half_angle_rad);
  // Driving, the leg ends at its range; turning, it goes on until clear to the full range.
  const double limit = motion_.turning() ? config_.blocked_range_m : leg_range_m_;
  // An empty window (NaN: no ray in the cone) is blocked too: no evidence of a clear path.
  blocked_ = !(static_cast<double>(front_range_m_) >= limit);
  const bool was_turning = motion_.turning();
  const Twist t = motion_.step(blocked_);
  if (was_turning && !motion_.turning()) draw_leg();
  return t;
}

}  // namespace bcnav::fw::nav
