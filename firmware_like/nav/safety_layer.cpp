#include "firmware_like/nav/safety_layer.hpp"

#include <algorithm>

#include "firmware_like/cells/angles.hpp"
#include "firmware_like/nav/scan_geometry.hpp"

namespace bcnav::fw::nav {

SafetyLayer::SafetyLayer(const SafetyConfig& config) : config_(config) {}

std::optional<Twist> SafetyLayer::step(const cells::ScanView& scan, const hal::ContactData& contact,
                                       double dt_s) {
  const double dt = std::max(dt_s, 0.0);
  const bool new_contact = contacts_known_ && contact.contacts_total > contacts_seen_;
  contacts_seen_ = contact.contacts_total;
  contacts_known_ = true;

  if (phase_ == Phase::kIdle) {
    const float near = min_range_within(scan, 0.0, config_.touch_half_angle_rad);
    // A NaN here means no ray in the window; that is the input monitor's business, not a wall.
    const bool about_to_touch = static_cast<double>(near) < config_.radius_m + config_.margin_m;
    if (!(about_to_touch || new_contact || contact.touching)) {
      return std::nullopt;
    }
    ++interventions_;
    phase_ = Phase::kBackingOff;
    phase_time_s_ = 0.0;
  }

  if (phase_ == Phase::kBackingOff) {
    const float behind = min_range_within(scan, std::numbers::pi, config_.touch_half_angle_rad);
    const bool rear_blocked =
        static_cast<double>(behind) < config_.radius_m + config_.rear_margin_m;
    // The tolerance keeps a whole number of ticks despite the sum of dt rounding up.
    if (phase_time_s_ < config_.backoff_s - 1e-9 && !rear_blocked) {
      phase_time_s_ += dt;
      return Twist{-config_.backoff_mps, 0.0};
    }
    // Toward the side with the larger mean range.
    const double left = mean_range_within(scan, std::numbers::pi / 2.0, std::numbers::pi / 2.0);
    const double right = mean_range_within(scan, -std::numbers::pi / 2.0, std::numbers::pi / 2.0);
    sign_ = left >= right ? 1 : -1;
    phase_ = Phase::kTurning;
    turned_rad_ = 0.0;
  }

  // kTurning
  const float front = min_range_within(scan, 0.0, config_.clear_half_angle_rad);
  const bool clear = static_cast<double>(front) >= config_.clear_range_m && !contact.touching;
  if (clear || turned_rad_ >= cells::kTwoPi) {
    phase_ = Phase::kIdle;
    return std::nullopt;
  }
  turned_rad_ += config_.turn_rps * dt;
  return Twist{0.0, sign_ * config_.turn_rps};
}

}  // namespace bcnav::fw::nav
