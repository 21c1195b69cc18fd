// The paper's CNN-driven exploration on predicted boundary activations: the front is blocked
// when the mean of the front cells (within +-front_cells_half_angle of straight ahead; for b8
// at 45 degrees: cells 7, 0, 1) exceeds the mean of all cells; then the robot turns in place
// in a seeded random direction until that no longer holds. The rule is relative: it turns
// towards open space, but it cannot see a wall ahead when every cell is saturated (a dead end).
#pragma once

#include <cstdint>
#include <span>

#include "firmware_like/cells/front_cells.hpp"
#include "firmware_like/nav/forward_turn.hpp"
#include "firmware_like/nav/twist.hpp"

namespace bcnav::fw::nav {

struct CnnPaperPolicyConfig {
  double forward_mps = 1.0;
  double turn_rps = 0.4;
  double front_cells_half_angle_rad = cells::kFrontHalfAngleRad;
  std::uint64_t seed = 1;
};

class CnnPaperPolicy {
 public:
  explicit CnnPaperPolicy(const CnnPaperPolicyConfig& config = {});

  // activations: the d boundary cells, cell 0 straight ahead, counter-clockwise. No cells (or a
  // NaN) reads as blocked: turning in place is the one motion that cannot hit a wall.
  Twist step(std::span<const float> activations, double dt_s);

  bool turning() const { return motion_.turning(); }
  bool blocked() const { return blocked_; }
  const CnnPaperPolicyConfig& config() const { return config_; }

 private:
  CnnPaperPolicyConfig config_;
  ForwardTurn motion_;
  bool blocked_ = false;
};

}  // namespace bcnav::fw::nav
