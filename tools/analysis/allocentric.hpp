// Egocentric cells -> world (allocentric) directions, for the paper's Figure 6 style analysis:
// which of a frame's d cells looks North, South, East or West given the robot's heading.
// Cells are egocentric: cell 0 points straight ahead, indices grow counter-clockwise, cell t at
// t * 2 pi / d. World directions: East = 0, North = pi/2, counter-clockwise (as the pose yaw).
#pragma once

#include <array>
#include <cmath>
#include <numbers>

namespace bcnav::tools::analysis {

enum class Compass : int { kEast = 0, kNorth = 1, kWest = 2, kSouth = 3 };

inline constexpr std::array<Compass, 4> kCompassDirections = {Compass::kEast, Compass::kNorth,
                                                              Compass::kWest, Compass::kSouth};

inline double compass_angle_rad(Compass c) {
  return static_cast<int>(c) * (std::numbers::pi / 2.0);
}

inline const char* compass_name(Compass c) {
  switch (c) {
    case Compass::kEast:
      return "E";
    case Compass::kNorth:
      return "N";
    case Compass::kWest:
      return "W";
    case Compass::kSouth:
      return "S";
  }
  return "?";
}

// The egocentric cell (0..d-1) that looks toward world direction phi when the robot's yaw is
// psi: round((phi - psi) / (2 pi / d)) mod d. Ties (exactly between two cells) round away
// from zero, as std::round does. d <= 0 returns -1.
inline int egocentric_cell_for_direction(double phi_rad, double yaw_rad, int d) {
  if (d <= 0) return -1;
  const double step = 2.0 * std::numbers::pi / d;
  const long k = std::lround((phi_rad - yaw_rad) / step);
  const long m = k % d;
  return static_cast<int>(m < 0 ? m + d : m);
}

// The cells looking E, N, W, S (in Compass order) for a frame with heading yaw.
inline std::array<int, 4> compass_cells(double yaw_rad, int d) {
  std::array<int, 4> out{};
  for (Compass c : kCompassDirections) {
    out[static_cast<std::size_t>(c)] =
        egocentric_cell_for_direction(compass_angle_rad(c), yaw_rad, d);
  }
  return out;
}

}  // namespace bcnav::tools::analysis
