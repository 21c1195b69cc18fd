#include "sim_backend/simulation/simulation.hpp"

#include <cmath>
#include <stdexcept>

#include "sim_backend/world/world_loader.hpp"

namespace bcnav::sim {

namespace {

const Pose2& spawn_pose(const World& world, int index) {
  if (index < 0 || static_cast<std::size_t>(index) >= world.spawns.size()) {
    throw std::invalid_argument("spawn index " + std::to_string(index) + " out of range: world " +
                                world.name + " has " + std::to_string(world.spawns.size()) +
                                " spawn poses");
  }
  return world.spawns[static_cast<std::size_t>(index)];
}

SimConfig with_derived_seeds(SimConfig c) {
  // One user-facing seed; each noisy sensor gets its own stream.
  c.laser.seed = c.seed * 2654435761u + 1u;
  c.camera.seed = c.seed * 2654435761u + 2u;
  return c;
}

}  // namespace

Simulation::Simulation(const SimConfig& config)
    : config_(with_derived_seeds(config)),
      world_(std::make_unique<const World>(
          load_world(config.world.empty() ? std::string(kDefaultWorld) : config.world))),
      outline_(make_outline(*world_)),
      robot_(outline_, config_.robot, spawn_pose(*world_, config_.spawn)),
      laser_(outline_, config_.laser),
      camera_(*world_, outline_, config_.camera),
      period_ns_(static_cast<std::int64_t>(std::llround(1e9 / config_.rate_hz))) {
  if (!(config_.rate_hz > 0.0) || config_.camera_every < 1) {
    throw std::invalid_argument("rate must be positive and camera_every at least 1");
  }
}

void Simulation::advance() {
  robot_.step(static_cast<double>(period_ns_) * 1e-9);
  ++tick_;
}

}  // namespace bcnav::sim
