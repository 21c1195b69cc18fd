// The allocentric cells: head direction (where the robot faces) and grid (where it is), both
// computed from the pose, as the authors' code does.
#pragma once

#include <span>

namespace bcnav::fw::cells {

// 12 cells; cell t prefers heading a_t = t * 2*pi/12 counter-clockwise from +x (East):
// (cos(yaw - a_t) + 1) / 2. false (out untouched) when out has fewer than 12 elements.
bool head_direction_cells(double yaw_rad, std::span<float> out);

// 24 cells: G_t = 0.5 * sin(P_t + 2*pi*x/F_t) * sin(P_t + 2*pi*y/F_t) + 0.5 with spatial
// period F_t = 0.3 + t*0.7/24 m and phase P_t = t*pi/4 (the authors' constants). false (out
// untouched) when out has fewer than 24 elements.
bool grid_cells(double x_m, double y_m, std::span<float> out);

}  // namespace bcnav::fw::cells
