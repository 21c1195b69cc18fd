#include "firmware_like/nav/blind_policy.hpp"

namespace bcnav::fw::nav {

BlindPolicy::BlindPolicy(const BlindPolicyConfig& config)
    : config_(config),
      rng_(config.seed),
      left_s_(uniform(config.forward_min_s, config.forward_max_s)) {}

double BlindPolicy::uniform(double lo, double hi) {
  // The top 53 bits as a double in [0, 1): exact, and the same on every build.
  const double u = static_cast<double>(rng_.next() >> 11) * 0x1.0p-53;
  return lo + (hi - lo) * u;
}

Twist BlindPolicy::step(double dt_s) {
  left_s_ -= dt_s;
  if (left_s_ <= 0.0) {
    turning_ = !turning_;
    if (turning_) {
      sign_ = rng_.sign();
      left_s_ = uniform(config_.turn_min_s, config_.turn_max_s);
    } else {
      left_s_ = uniform(config_.forward_min_s, config_.forward_max_s);
    }
  }
  return turning_ ? Twist{0.0, sign_ * config_.turn_rps} : Twist{config_.forward_mps, 0.0};
}

}  // namespace bcnav::fw::nav
