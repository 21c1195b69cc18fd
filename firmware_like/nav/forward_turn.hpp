// The paper's motion rule, shared by the laser and the paper-CNN policies: drive forward while
// the front is clear; when it becomes blocked, pick a random turn direction and turn in place
// until it is clear again. The direction is drawn once per blockage and held, so the robot
// does not oscillate while turning.
#pragma once

#include <cstdint>

#include "firmware_like/nav/turn_rng.hpp"
#include "firmware_like/nav/twist.hpp"

namespace bcnav::fw::nav {

class ForwardTurn {
 public:
  ForwardTurn(double forward_mps, double turn_rps, std::uint64_t seed)
      : forward_mps_(forward_mps), turn_rps_(turn_rps), rng_(seed) {}

  Twist step(bool blocked) {
    if (!blocked) {
      turning_ = false;
      return Twist{forward_mps_, 0.0};
    }
    if (!turning_) {
      turning_ = true;
      sign_ = rng_.sign();
    }
    return Twist{0.0, sign_ * turn_rps_};
  }

  bool turning() const { return turning_; }
  int turn_sign() const { return sign_; }  // of the current (or last) turn

 private:
  double forward_mps_;
  double turn_rps_;
  TurnRng rng_;
  bool turning_ = false;
  int sign_ = 1;
};

}  // namespace bcnav::fw::nav
