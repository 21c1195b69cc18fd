// What a world that loads must survive, shared by the seeded world fuzz test (gtest) and the
// libFuzzer target world_libfuzzer: the laser and the camera renderer over it, from a few
// poses, with finite, in-range outputs. A world the loader accepts must never crash a sensor.
#pragma once

#include <string>

#include "sim_backend/world/world.hpp"

namespace bcnav::test {

// "" when a laser scan from each pose (the first spawns, the centre and the corners of the
// world's bounds) reads finite ranges within the laser's limits and a small camera frame
// renders from each, twice alike; else what went wrong, naming the pose.
std::string sense_world(const sim::World& world);

}  // namespace bcnav::test
