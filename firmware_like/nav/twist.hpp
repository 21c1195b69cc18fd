// A drive command as the policies produce it: forward speed and yaw rate (counter-clockwise
// positive), in the robot frame.
#pragma once

namespace bcnav::fw::nav {

struct Twist {
  double linear_mps = 0.0;
  double angular_rps = 0.0;
};

}  // namespace bcnav::fw::nav
