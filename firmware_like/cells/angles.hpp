// Angle wrapping shared by the cells and the policies (double precision: ray angles are built
// from float fields, and a sector boundary must not move with rounding).
#pragma once

#include <cmath>
#include <numbers>

namespace bcnav::fw::cells {

inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

// To [0, 2*pi).
inline double wrap_two_pi(double a) {
  double w = std::fmod(a, kTwoPi);
  if (w < 0.0) {
    w += kTwoPi;
  }
  return w >= kTwoPi ? 0.0 : w;
}

// To [-pi, pi).
inline double wrap_pi(double a) {
  return wrap_two_pi(a + std::numbers::pi) - std::numbers::pi;
}

}  // namespace bcnav::fw::cells
