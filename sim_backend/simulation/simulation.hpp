// The simulated robot in one object: a world, its Simbody robot, its laser and its camera,
// advanced one control period at a time. No DDS here: the DDS node (sim_backend/node) wraps it
// for bcnav-sim, and the controller's loopback HAL runs it in the same process.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "sim_backend/physics/robot.hpp"
#include "sim_backend/sensors/camera.hpp"
#include "sim_backend/sensors/laser.hpp"
#include "sim_backend/world/outline.hpp"
#include "sim_backend/world/world.hpp"

namespace bcnav::sim {

struct SimConfig {
  std::string world;       // built-in name or file; empty = the default world
  int spawn = 0;           // index into the world's spawn poses
  double rate_hz = 20.0;   // control period = physics step = scan/pose rate
  int camera_every = 2;    // a camera frame every N ticks (10 Hz at 20 Hz)
  std::uint32_t seed = 1;  // sensor noise seeds derive from it
  LaserConfig laser;
  CameraConfig camera;
  RobotConfig robot;
};

class Simulation {
 public:
  explicit Simulation(const SimConfig& config);  // throws WorldError for a bad world
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // The drive command for the next period(s).
  void command(double linear_mps, double angular_rps) {
    robot_.set_command(linear_mps, angular_rps);
  }
  // Advances one control period; tick() grows by one.
  void advance();

  std::uint64_t tick() const { return tick_; }
  std::int64_t period_ns() const { return period_ns_; }
  std::int64_t stamp_ns() const { return static_cast<std::int64_t>(tick_) * period_ns_; }
  bool camera_due() const { return tick_ % static_cast<std::uint64_t>(config_.camera_every) == 0; }

  // Sensors at the current tick.
  void scan(std::span<float> ranges) { laser_.scan(robot_.state().pose, ranges); }
  void render(std::span<std::uint8_t> rgb) { camera_.render(robot_.state().pose, rgb); }
  RobotState state() const { return robot_.state(); }
  // Contacts that began, lasted or ended during the last advance().
  const std::vector<ContactReport>& contacts() const { return robot_.contacts(); }
  std::uint32_t contacts_total() const { return robot_.contacts_total(); }

  const World& world() const { return *world_; }
  const SimConfig& config() const { return config_; }
  const Laser& laser() const { return laser_; }
  const Camera& camera() const { return camera_; }

 private:
  SimConfig config_;
  std::unique_ptr<const World> world_;  // stable address: the sensors keep references
  Outline outline_;
  RobotSim robot_;
  Laser laser_;
  Camera camera_;
  std::int64_t period_ns_;
  std::uint64_t tick_ = 0;
};

}  // namespace bcnav::sim
