#include "firmware_like/nav/clearance_policy.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "firmware_like/cells/angles.hpp"
#include "firmware_like/cells/boundary.hpp"

namespace bcnav::fw::nav {

ClearancePolicy::ClearancePolicy(const ClearancePolicyConfig& config)
    : config_(config), rng_(config.seed) {}

Twist ClearancePolicy::step(std::span<const float> activations, double dt_s) {
  const int d = static_cast<int>(activations.size());
  bool valid = d > 0 && d <= cells::kMaxCellCount;
  for (int t = 0; valid && t < d; ++t) {
    valid = !std::isnan(activations[static_cast<std::size_t>(t)]);
  }
  if (!valid) {
    blocked_ = true;
    if (!turning_) {
      turning_ = true;
      sign_ = rng_.sign();
      turned_rad_ = 0.0;
    }
    return Twist{0.0, sign_ * config_.turn_rps};
  }

  // Fast attack, slow release.
  const auto fall = static_cast<float>(config_.release_per_s * std::max(dt_s, 0.0));
  for (int t = 0; t < d; ++t) {
    const auto i = static_cast<std::size_t>(t);
    const float a = std::clamp(activations[i], 0.0f, 1.0f);
    smooth_[i] = (cells_ != d) ? a : std::max(a, smooth_[i] - fall);
  }
  cells_ = d;

  double centre_max = 0.0;
  double left_diag = 0.0;
  double right_diag = 0.0;
  double left_sum = 0.0;
  double right_sum = 0.0;
  int left_n = 0;
  int right_n = 0;
  double raw_left_diag = 0.0;  // unsmoothed: the jump test needs the newest frame
  double raw_right_diag = 0.0;
  for (int t = 0; t < d; ++t) {
    const double f = static_cast<double>(smooth_[static_cast<std::size_t>(t)]);
    const double a = cells::wrap_pi(cells::cell_direction(t, d));
    const double abs_a = std::abs(a);
    if (abs_a > config_.centre_half_angle_rad + 1e-9 &&
        abs_a <= config_.side_half_angle_rad + 1e-9) {
      const double raw = static_cast<double>(activations[static_cast<std::size_t>(t)]);
      double& diag = a > 0.0 ? raw_left_diag : raw_right_diag;
      diag = std::max(diag, raw);
    }
    if (abs_a <= config_.centre_half_angle_rad + 1e-9) {
      centre_max = std::max(centre_max, f);
    } else if (abs_a <= config_.side_half_angle_rad + 1e-9) {
      double& diag = a > 0.0 ? left_diag : right_diag;
      diag = std::max(diag, f);
    }
    // The two halves for choosing a turn; cells straight ahead and behind belong to neither.
    if (abs_a > 1e-9 && abs_a < std::numbers::pi - 1e-9) {
      if (a > 0.0) {
        left_sum += f;
        ++left_n;
      } else {
        right_sum += f;
        ++right_n;
      }
    }
  }

  // A diagonal cell that jumps into saturation saw something appear within sqrt(k) beside the
  // path (a pillar or a corner that slipped between the cell directions); a wall the robot
  // converges on rises through block_activation first and is left to the centring term.
  int alarm_side = 0;  // +1 left, -1 right
  if (!turning_ && previous_valid_) {
    if (left_diag >= config_.side_saturated && prev_left_diag_ < config_.block_activation) {
      alarm_side = 1;
    } else if (right_diag >= config_.side_saturated &&
               prev_right_diag_ < config_.block_activation) {
      alarm_side = -1;
    }
  }
  prev_left_diag_ = raw_left_diag;
  prev_right_diag_ = raw_right_diag;
  previous_valid_ = true;

  if (turning_) {
    turned_rad_ += config_.turn_rps * std::max(dt_s, 0.0);
    const bool full_turn = turned_rad_ >= cells::kTwoPi;
    const double clear_at = full_turn ? config_.block_activation : config_.clear_activation;
    const double alarm_diag = alarm_side_ > 0 ? raw_left_diag : raw_right_diag;
    const bool alarm_clear = alarm_side_ == 0 || full_turn || alarm_diag < config_.side_saturated;
    turning_ = !(centre_max < clear_at && alarm_clear);
    if (!turning_) {
      alarm_side_ = 0;
    }
  } else if (alarm_side != 0) {
    turning_ = true;
    turned_rad_ = 0.0;
    alarm_side_ = alarm_side;
    sign_ = -alarm_side;  // away from it
  } else if (centre_max >= config_.block_activation) {
    turning_ = true;
    turned_rad_ = 0.0;
    const double left = left_n > 0 ? left_sum / left_n : 0.0;
    const double right = right_n > 0 ? right_sum / right_n : 0.0;
    if (std::abs(left - right) < config_.tie_margin) {
      sign_ = rng_.sign();
    } else {
      sign_ = left < right ? 1 : -1;  // counter-clockwise = toward the left
    }
  }
  blocked_ = centre_max >= config_.block_activation;
  if (turning_) {
    return Twist{0.0, sign_ * config_.turn_rps};
  }

  // Speed from the centre distance: L = sqrt(k / F), saturated F means "at most sqrt(k)".
  const double sqrt_k = std::sqrt(config_.k);
  const double centre_m = centre_max > 0.0 ? std::sqrt(config_.k / centre_max) : 1e9;
  const double span = std::max(config_.slow_start_m - sqrt_k, 1e-6);
  const double s = std::clamp((centre_m - sqrt_k) / span, 0.0, 1.0);
  double v = config_.near_mps + s * (config_.forward_mps - config_.near_mps);
  if (std::max(left_diag, right_diag) >= config_.side_saturated) {
    v = std::min(v, config_.near_mps);
  }
  // Steer away from the busier diagonal: positive yaw rate turns left, away from the right.
  const double w = config_.centring_gain_rps * (right_diag - left_diag);
  return Twist{v, w};
}

}  // namespace bcnav::fw::nav
