// The rules the built-in worlds keep and every generated world is checked against before it is
// written: any two surfaces either touch or leave at least 2 m (a 0.5 m robot that turns away
// from anything closer than 2 m ahead still gets through), and every spawn keeps 0.9 m clear
// (room to turn).
#pragma once

#include <string>

#include "sim_backend/world/world.hpp"

namespace bcnav::sim {

// Why `world` breaks a rule, naming the surfaces or the spawn and the distance; "" when it
// keeps them all. Surfaces are numbered as SurfaceIds does.
std::string check_world_rules(const World& world, double min_gap_m = 2.0,
                              double spawn_clearance_m = 0.9);

}  // namespace bcnav::sim
