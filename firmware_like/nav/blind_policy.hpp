// The lower bound of the experiment: a driver that ignores every sensor. It drives forward at
// the policies' speed for a random time, then turns in place in a random direction for a
// random time, and again - the same motion vocabulary as the paper's rule, with the timing
// drawn instead of perceived. Whatever a perceiving policy scores above it is what perception
// gains.
#pragma once

#include <cstdint>

#include "firmware_like/nav/turn_rng.hpp"
#include "firmware_like/nav/twist.hpp"

namespace bcnav::fw::nav {

struct BlindPolicyConfig {
  double forward_mps = 1.0;
  double turn_rps = 0.4;
  double forward_min_s = 2.0, forward_max_s = 8.0;  // uniform: mean 5 s, about 5 m
  double turn_min_s = 1.0, turn_max_s = 5.0;        // uniform: 0.4 to 2 rad
  std::uint64_t seed = 1;
};

class BlindPolicy {
 public:
  explicit BlindPolicy(const BlindPolicyConfig& config = {});

  // One control tick of dt_s seconds.
  Twist step(double dt_s);

  bool turning() const { return turning_; }
  const BlindPolicyConfig& config() const { return config_; }

 private:
  double uniform(double lo, double hi);

  BlindPolicyConfig config_;
  TurnRng rng_;
  bool turning_ = false;
  int sign_ = 1;
  double left_s_;  // of the current leg
};

}  // namespace bcnav::fw::nav
