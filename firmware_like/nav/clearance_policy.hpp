// ClearancePolicy: exploration on predicted boundary activations that tries not to touch walls.
//
// Why not the paper's rule: "front mean above the mean of all cells" is relative. In a corridor
// or a dead end every cell is saturated (F = 1 within sqrt(k) = 2 m), the means are equal and the
// robot drives into the wall ahead; in a large room it turns away from walls 5 m off.
//
// What the cells say: F < 1 inverts to a distance, L = sqrt(k / F); F = 1 only says "within
// sqrt(k)". So the rule is absolute, on what is known:
//  - Smoothing with fast attack, slow release: an activation that rises is taken at once (a wall
//    appears: react now), one that falls decays at release_per_s at most, so a single optimistic
//    CNN frame does not open a path and the robot does not dither at a threshold.
//  - Blocked when a centre cell (within +-centre_half_angle; b8: cell 0, b24: cells 23, 0, 1)
//    reaches block_activation (0.9: about 2.1 m at k = 4); clear again only when all of them
//    fall to clear_activation (0.6: about 2.6 m). The gap is the hysteresis.
//  - The body: the diagonal cells (centre_half_angle < |a| <= side_half_angle) see what the
//    0.5 m wide robot would sweep past. When one of them is saturated the robot slows to
//    near_mps and steers away from the busier diagonal (a centring term), so it neither grazes
//    a wall it converges on slowly nor stops in a corridor.
//  - Speed follows the estimated centre distance: forward_mps beyond slow_start_m, down to
//    near_mps at sqrt(k), so the braking distance shrinks as the clearance does.
//  - A diagonal cell that jumps into saturation in one frame (from below block_activation) saw
//    something appear within sqrt(k) beside the path, typically a pillar or corner that slipped
//    between the cell directions: the robot turns in place away from it until that cell is no
//    longer saturated (and the centre is clear). A wall it converges on rises gradually instead.
//  - When blocked it turns toward the more open side (the half of the cells with the lower mean
//    activation), a seeded coin when the sides are within tie_margin; the direction is held
//    until clear. After a full turn without a clear direction the clear threshold drops to the
//    block threshold, so a tight spot does not trap it forever.
#pragma once

#include <array>
#include <cstdint>
#include <numbers>
#include <span>

#include "firmware_like/cells/cell_kind.hpp"
#include "firmware_like/nav/turn_rng.hpp"
#include "firmware_like/nav/twist.hpp"

namespace bcnav::fw::nav {

struct ClearancePolicyConfig {
  double k = 4.0;  // of the cells the activations predict
  double forward_mps = 1.0;
  double near_mps = 0.35;
  double turn_rps = 0.4;
  double slow_start_m = 4.0;
  double centre_half_angle_rad = 20.0 * std::numbers::pi / 180.0;
  double side_half_angle_rad = 60.0 * std::numbers::pi / 180.0;
  double block_activation = 0.9;
  double clear_activation = 0.6;
  double side_saturated = 0.98;    // a diagonal cell at or above this is "within sqrt(k)"
  double centring_gain_rps = 0.4;  // yaw rate per unit of diagonal activation difference
  double release_per_s = 2.0;      // largest fall of a smoothed activation per second
  double tie_margin = 0.05;
  std::uint64_t seed = 1;
};

class ClearancePolicy {
 public:
  explicit ClearancePolicy(const ClearancePolicyConfig& config = {});

  // activations: d <= kMaxCellCount boundary cells, cell 0 ahead, counter-clockwise. Empty,
  // too many, or NaN cells read as blocked (turning in place cannot hit a wall).
  Twist step(std::span<const float> activations, double dt_s);

  bool turning() const { return turning_; }
  bool blocked() const { return blocked_; }
  int turn_sign() const { return sign_; }
  const ClearancePolicyConfig& config() const { return config_; }

 private:
  ClearancePolicyConfig config_;
  TurnRng rng_;
  std::array<float, cells::kMaxCellCount> smooth_{};
  int cells_ = 0;  // d of the smoothed state; a change of d restarts the smoothing
  bool turning_ = false;
  bool blocked_ = false;
  int sign_ = 1;
  double turned_rad_ = 0.0;
  int alarm_side_ = 0;  // the side of a diagonal alarm being turned away from, 0 = none
  bool previous_valid_ = false;
  double prev_left_diag_ = 0.0;
  double prev_right_diag_ = 0.0;
};

}  // namespace bcnav::fw::nav
