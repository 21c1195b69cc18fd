// The robot as a Simbody multibody system: a planar base on a differential drive, with
// compliant contact against the world's outline. Simbody stays behind this interface.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "sim_backend/world/outline.hpp"

namespace bcnav::sim {

struct RobotConfig {
  double radius_m = 0.25;
  double mass_kg = 10.0;
  double wheel_base_m = 0.40;  // distance between the two drive wheels
  double wheel_radius_m = 0.05;
  double max_wheel_speed_mps = 1.2;       // rim speed limit of each wheel (top speed 1.2 m/s)
  double max_wheel_accel_mps2 = 2.0;      // rim acceleration limit of each wheel's setpoint
  double max_wheel_torque_nm = 1.5;       // motor torque limit per wheel
  double contact_stiffness_npm = 2e5;     // compliant contact: normal force per metre of depth
  double contact_damping = 3.0;           // Hunt-Crossley dissipation, s/m (see robot.cpp)
  double contact_friction = 0.4;          // Coulomb coefficient along the contact tangent
  double wheel_servo_gain_nspm = 300.0;   // motor velocity servo: traction N per m/s of error
  double tyre_friction = 0.8;             // Coulomb limit of the tyre forces (x wheel load)
  double friction_slip_speed_mps = 0.02;  // regularisation of tyre and contact friction
  double integrator_accuracy = 1e-5;      // Runge-Kutta-Merson relative error per step
  double integrator_max_step_s = 0.005;   // longest integrator step (see robot.cpp)
};

enum class ContactPhase : std::uint8_t { kBegin = 1, kOngoing = 2, kEnd = 3 };

struct ContactReport {
  ContactPhase phase = ContactPhase::kBegin;
  std::uint32_t surface_id = 0;
  Eigen::Vector2d point{0, 0};   // on the obstacle surface
  Eigen::Vector2d normal{0, 0};  // unit, obstacle towards robot
  double depth_m = 0.0;
  double force_n = 0.0;
};

struct RobotState {
  Pose2 pose;
  double forward_mps = 0.0;  // velocity along the heading
  double lateral_mps = 0.0;  // sideways slip velocity
  double yaw_rate_rps = 0.0;
  double wheel_left_mps = 0.0;  // rim speeds
  double wheel_right_mps = 0.0;
};

class RobotSim {
 public:
  // The outline is copied. Throws std::invalid_argument naming the field of a config value
  // out of range, or for a non-finite spawn pose.
  RobotSim(const Outline& outline, const RobotConfig& config, const Pose2& spawn);
  ~RobotSim();
  RobotSim(const RobotSim&) = delete;
  RobotSim& operator=(const RobotSim&) = delete;

  // The commanded body velocity, held until the next call. The drive turns it into wheel
  // setpoints, limited in speed and acceleration; the motors track them within their torque.
  // Throws std::invalid_argument for a non-finite command.
  void set_command(double linear_mps, double angular_rps);

  // Advances the simulation by exactly dt seconds (dt > 0, else std::invalid_argument); the
  // command is held constant during the step.
  void step(double dt_s);

  double time() const;
  RobotState state() const;

  // The rim speed setpoints (left, right) the motors track now: the command after the speed
  // limit, on its way there at the acceleration limit.
  Eigen::Vector2d wheel_setpoints() const;

  // Contacts that began, lasted or ended during the last step(): one report per surface, with
  // the point, normal, depth and normal force of the step's deepest sample (taken at every
  // integrator step); End reports carry the last point and normal, depth and force 0.
  const std::vector<ContactReport>& contacts() const;
  std::uint32_t contacts_total() const;  // contacts begun since construction or reset

  // Internal integrator steps taken since construction (for benchmarks).
  std::uint64_t integrator_steps() const;

  // Puts the robot at `pose` at rest, with zero command and setpoints, and forgets the contact
  // history (contacts_total() restarts at 0). Simulation time keeps running.
  void reset(const Pose2& pose);
  const RobotConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bcnav::sim
