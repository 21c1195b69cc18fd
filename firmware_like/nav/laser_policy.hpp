// The paper's laser-driven exploration: forward at 1 m/s until the front range drops below
// 2 m, then turn in place at 0.4 rad/s in a seeded random direction until it is clear.
//
// "Front range" is the minimum over the rays within +-front_half_angle of straight ahead. The
// laser sits at the robot's centre, so a cone narrower than the robot misses a corner that the
// 0.5 m wide body then clips. Measured with bcnav-nav-eval (24 rays, 5 training worlds, 3 spawns,
// 8 seeds, 60 s): +-10 deg (ray 0 alone) gives 526 contacts in 375 m; +-15 deg (rays 0, +-15)
// none. The default, +-30 deg, adds a margin for corners at 15-30 deg bearing that a denser
// scan would otherwise only catch within 0.5 m, for 3% less distance; the same zero contacts.
//
// Close approaches (approach_min_m > 0, for training runs): the paper's rule never brings the
// robot nearer than 2 m to the wall it faces, so a network trained on its frames has never seen
// a wall that fills the picture - which is what a camera-driven robot that misjudged a wall at
// 2 m sees next. With approach_min_m set, each forward leg ends at a distance drawn uniformly in
// [approach_min_m, blocked_range_m] (its own seeded draw, so the turn directions are those of
// the plain rule), and the turn that follows goes on until the front is clear to
// blocked_range_m, so the next leg starts with room. 0 (the default) is the paper's rule.
#pragma once

#include <cstdint>
#include <numbers>

#include "firmware_like/cells/scan_view.hpp"
#include "firmware_like/nav/forward_turn.hpp"
#include "firmware_like/nav/turn_rng.hpp"
#include "firmware_like/nav/twist.hpp"

namespace bcnav::fw::nav {

struct LaserPolicyConfig {
  double forward_mps = 1.0;
  double turn_rps = 0.4;
  double blocked_range_m = 2.0;
  double front_half_angle_rad = 30.0 * std::numbers::pi / 180.0;
  double approach_min_m = 0.0;  // > 0: legs end at a distance in [this, blocked_range_m]
  std::uint64_t seed = 1;
};

class LaserPolicy {
 public:
  explicit LaserPolicy(const LaserPolicyConfig& config = {});

  // One control tick. dt_s is unused (the rule has no timing) but kept for a uniform API.
  Twist step(const cells::ScanView& scan, double dt_s);

  bool turning() const { return motion_.turning(); }
  bool blocked() const { return blocked_; }
  float front_range_m() const { return front_range_m_; }
  double leg_range_m() const { return leg_range_m_; }  // where the current forward leg ends
  const LaserPolicyConfig& config() const { return config_; }

 private:
  void draw_leg();

  LaserPolicyConfig config_;
  ForwardTurn motion_;
  TurnRng approach_rng_;
  double leg_range_m_ = 0.0;  // set by draw_leg() at construction and after each turn
  bool blocked_ = false;
  float front_range_m_ = 0.0f;
};

}  // namespace bcnav::fw::nav
