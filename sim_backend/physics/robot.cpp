// The robot as a Simbody multibody system.
//
// Model
//   * One body: a uniform disk (radius_m, mass_kg, I_zz = m r^2 / 2) on a MobilizedBody::Planar
//     on Ground: q = (yaw, x, y), world frame x East, y North, z up. Gravity only sets the tyre
//     loads (m g, shared by the two drive wheels); the planar joint carries the weight.
//   * Differential drive. The command (v, w) gives rim speed targets l = v - w b/2,
//     r = v + w b/2; if either exceeds max_wheel_speed_mps both are scaled by the same factor,
//     which keeps the curvature. The setpoints move to the targets along a straight line in
//     (l, r) at max_wheel_accel_mps2 for the wheel that has further to go, so both arrive
//     together and the curvature stays that of the command while ramping. The setpoint is an
//     explicit function of time between commands (no extra state variable), and the moment it
//     reaches the target is made an integrator step boundary, so its kink never falls inside
//     a step.
//   * Each wheel's motor is a velocity servo applying a traction force along the heading at the
//     wheel's ground point, clamped to +-F_max, F_max = min(torque / wheel radius, tyre
//     friction * wheel load). With e_l, e_r the rim speed errors (setpoint - rim speed),
//     F_l,r = K ((e_l + e_r) / 2 -+ g (e_r - e_l)), g = 2 I / (m b^2): a plain per-wheel servo
//     (F = K e) would drive the base with time constant m / 2K but turn it with 2 I / K b^2, and
//     the mismatch makes a wheel overshoot its setpoint (by 0.3 % in the tests) whenever both
//     modes settle together; the cross term gives both modes m / 2K (17 ms by default), so rim
//     speeds approach their setpoints without overshoot and never exceed the speed limit in
//     free driving. The rim speed is the ground velocity of the wheel point along the
//     heading: the wheel rolls without longitudinal slip.
//   * A lateral tyre force -mu N v_lat / sqrt(v_lat^2 + v_s^2) at each wheel resists sideways
//     slip: viscous below v_s, Coulomb-limited above, never a hard constraint, so a wall can
//     push the robot sideways.
//   * Contact: a Force::Custom element. For every outline primitive within radius_m of the
//     centre, depth x = radius - distance, normal n from the closest point towards the
//     centre, normal force k x (1 + c xdot) >= 0 (Hunt-Crossley with a linear spring), and
//     regularised Coulomb friction along the tangent, applied at the closest point. A convex
//     vertex shared by two segments (a box corner, the joint of a polygon wall) is the closest
//     point of both: it is counted once. A wall is a zero-thickness segment whose force always
//     points from its closest point to the centre, so it only holds while the depth stays well
//     below the radius: at k = 2e5 N/m a 10 kg robot hitting a wall at 2.4 m/s penetrates
//     at most v sqrt(m/k) = 17 mm (7.6 mm measured, with the damping), and the motors
//     pushing at full torque hold it at 0.3 mm; the tests check that 0.5 radius is never
//     reached.
//
// Integration
//   RungeKuttaMersonIntegrator (4th order with an embedded error estimate), accuracy 1e-5,
//   steps of at most 5 ms, no interpolation, so every state handed out is a real integrator
//   state and step(dt) ends exactly at t + dt. Why error control rather than a fixed step: the
//   stiff parts come and go. In free driving the regularised tyre friction (time constant
//   v_s / (mu g) = 2.5 ms) and the servo (17 ms) are the fastest dynamics and the
//   integrator runs at its 5 ms cap, 10 steps per 50 ms control period; when a contact starts
//   (sqrt(k/m) = 141 rad/s, a force that jumps from nothing to hundreds of newtons) the error
//   estimate rejects the step that went too deep and retries it shorter, exactly there.
//   Measured over 60 s of random commands at up to twice top speed in a furnished room,
//   against a reference run at accuracy 1e-9 with 0.25 ms steps (largest position error;
//   integrator steps): error control with the 5 ms cap 1.2e-5 m, 12.7k steps; the same steps
//   with error control off (fixed 5 ms) 1.6e-2 m, 12.1k steps; fixed 2 ms 5.7e-3 m, 30k steps;
//   error control with a 2 ms cap 6e-6 m, 30k steps; with a 10 ms cap 7.5e-6 m, 9k steps, but
//   that runs at the explicit stability limit of the tyre friction (RK4-class methods are
//   stable to about 2.8 time constants, 7 ms) and lives on rejected steps, so 5 ms it is.
//   The cap also bounds how far a step can carry the robot into a wall before the error
//   estimate sees it: 12 mm at 2.4 m/s. The worst penetration measured is 7.6 mm (the fast
//   robot, 2.4 m/s, straight at a wall), 6 % of the 125 mm the tests allow.
//   Simbody's own bookkeeping dominates the cost (40 to 65 us per step on the 2-core build
//   machine, 5 force evaluations each; this model's forces are ~1 % of the profile), so what
//   matters is the step count and how often the integrator is re-initialised (a new command
//   costs about a quarter of a 50 ms period's work: tools/bench/physics_bench.cpp).
//   The command and the setpoint ramp live outside the Simbody State, so when they change the
//   integrator is re-initialised from its current state with the force cache invalidated;
//   nothing else carries over between commands (a command equal to the last one changes
//   nothing). Everything is single threaded and free of randomness: the same commands give
//   bit-identical states.
//
// Contact damping: Hunt-Crossley c = 3 s/m by default. With c = 0.5 the robot, pushed on by
// its motors, bounced off a wall 3 to 8 times before it settled (each bounce a new contact
// Begin); with c = 2 it still bounced once above 0.5 m/s; with c = 3 it stays on the wall from
// the first touch at 0.3, 0.6 and 1.2 m/s, like a robot with a soft bumper.

#include "sim_backend/physics/robot.hpp"

#include <Simbody.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace bcnav::sim {

namespace {

constexpr double kGravity = 9.80665;
constexpr int kMaxInternalStepsPerCall = 1000000;
// Two outline primitives whose closest points are this close share a vertex.
constexpr double kSharedVertexTolerance = 1e-9;
constexpr std::size_t kMaxContacts = 32;

// Regularised sign: v / sqrt(v^2 + vs^2), smooth, odd, |.| < 1.
double soft_sign(double v, double vs) {
  return v / std::sqrt(v * v + vs * vs);
}

void require_positive(double value, const char* name) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    std::ostringstream os;
    os << "RobotConfig." << name << " must be a positive finite number, got " << value;
    throw std::invalid_argument(os.str());
  }
}

void require_non_negative(double value, const char* name) {
  if (!(value >= 0.0) || !std::isfinite(value)) {
    std::ostringstream os;
    os << "RobotConfig." << name << " must be a finite number >= 0, got " << value;
    throw std::invalid_argument(os.str());
  }
}

void validate(const RobotConfig& c) {
  require_positive(c.radius_m, "radius_m");
  require_positive(c.mass_kg, "mass_kg");
  require_positive(c.wheel_base_m, "wheel_base_m");
  require_positive(c.wheel_radius_m, "wheel_radius_m");
  require_positive(c.max_wheel_speed_mps, "max_wheel_speed_mps");
  require_positive(c.max_wheel_accel_mps2, "max_wheel_accel_mps2");
  require_positive(c.max_wheel_torque_nm, "max_wheel_torque_nm");
  require_positive(c.contact_stiffness_npm, "contact_stiffness_npm");
  require_non_negative(c.contact_damping, "contact_damping");
  require_non_negative(c.contact_friction, "contact_friction");
  require_positive(c.wheel_servo_gain_nspm, "wheel_servo_gain_nspm");
  require_positive(c.tyre_friction, "tyre_friction");
  require_positive(c.friction_slip_speed_mps, "friction_slip_speed_mps");
  require_positive(c.integrator_accuracy, "integrator_accuracy");
  require_positive(c.integrator_max_step_s, "integrator_max_step_s");
  if (c.wheel_base_m >= 2.0 * c.radius_m) {
    std::ostringstream os;
    os << "RobotConfig.wheel_base_m (" << c.wheel_base_m
       << ") must be smaller than the base diameter (" << 2.0 * c.radius_m << ")";
    throw std::invalid_argument(os.str());
  }
}

void validate(const Pose2& p, const char* what) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.yaw)) {
    std::ostringstream os;
    os << what << " pose must be finite, got (" << p.x << ", " << p.y << ", " << p.yaw << ")";
    throw std::invalid_argument(os.str());
  }
}

// The wheel setpoints between two commands: a straight line in (left, right) from `start` to
// `start + delta`, reached at t0 + duration.
struct SetpointRamp {
  Eigen::Vector2d start{0, 0};  // (left, right) at t0
  Eigen::Vector2d delta{0, 0};  // target - start
  double t0 = 0.0;
  double duration = 0.0;  // 0: at the target from t0 on

  double end_time() const { return t0 + duration; }
  Eigen::Vector2d at(double t) const {
    if (duration <= 0.0 || t >= t0 + duration) {
      return start + delta;
    }
    const double f = std::max(0.0, (t - t0) / duration);
    return start + f * delta;
  }
};

// Position and velocity of the base in the world plane.
struct BaseMotion {
  Eigen::Vector2d c;  // centre
  double yaw = 0.0;
  Eigen::Vector2d v;  // centre velocity
  double w = 0.0;     // yaw rate
};

struct ContactSample {
  Proximity prox;
  double depth = 0.0;
  double normal_force = 0.0;
  Eigen::Vector2d force{0, 0};  // total (normal + friction) on the robot at prox.point
};

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Velocity of the robot's material point at p (world): v + w x (p - c).
Eigen::Vector2d point_velocity(const BaseMotion& m, const Eigen::Vector2d& p) {
  const Eigen::Vector2d r = p - m.c;
  return m.v + m.w * Eigen::Vector2d(-r.y(), r.x());
}

// The force model, shared by the Simbody force element and the contact reporter.
class RobotModel {
 public:
  RobotModel(Outline outline, const RobotConfig& config)
      : outline_(std::move(outline)),
        config_(config),
        // 2 I / (m b^2) with the disk's I = m r^2 / 2.
        servo_cross_gain_(config.radius_m * config.radius_m /
                          (config.wheel_base_m * config.wheel_base_m)) {}

  const RobotConfig& config() const { return config_; }
  SetpointRamp& ramp() { return ramp_; }
  const SetpointRamp& ramp() const { return ramp_; }

  double wheel_force_limit() const {
    const double wheel_load = 0.5 * config_.mass_kg * kGravity;
    return std::min(config_.max_wheel_torque_nm / config_.wheel_radius_m,
                    config_.tyre_friction * wheel_load);
  }

  // Contacts at this motion, deduplicated at shared vertices; returns how many.
  std::size_t contacts(const BaseMotion& m, std::array<ContactSample, kMaxContacts>& out) const {
    std::size_t n = 0;
    const double k = config_.contact_stiffness_npm;
    const double c = config_.contact_damping;
    const double mu = config_.contact_friction;
    const double vs = config_.friction_slip_speed_mps;
    for_each_within(outline_, m.c, config_.radius_m, [&](const Proximity& p) {
      for (std::size_t i = 0; i < n; ++i) {
        if ((out[i].prox.point - p.point).squaredNorm() <
            kSharedVertexTolerance * kSharedVertexTolerance) {
          return;
        }
      }
      if (n == kMaxContacts) {  // cannot happen with a sane outline; keep the first ones
        return;
      }
      ContactSample& s = out[n++];
      s.prox = p;
      s.depth = config_.radius_m - p.distance;
      const Eigen::Vector2d vp = point_velocity(m, p.point);
      const double depth_rate = -vp.dot(p.normal);
      s.normal_force = std::max(0.0, k * s.depth * (1.0 + c * depth_rate));
      const Eigen::Vector2d t(-p.normal.y(), p.normal.x());
      const double friction = -mu * s.normal_force * soft_sign(vp.dot(t), vs);
      s.force = s.normal_force * p.normal + friction * t;
    });
    return n;
  }

  // Total force (world) and moment about the centre on the base.
  void total_force(const BaseMotion& m, double t, Eigen::Vector2d& force, double& moment) const {
    force.setZero();
    moment = 0.0;
    const Eigen::Vector2d heading(std::cos(m.yaw), std::sin(m.yaw));
    const Eigen::Vector2d left(-heading.y(), heading.x());
    const double half_base = 0.5 * config_.wheel_base_m;
    const Eigen::Vector2d setpoint = ramp_.at(t);
    const double f_max = wheel_force_limit();
    const double lateral_max = config_.tyre_friction * 0.5 * config_.mass_kg * kGravity;
    const double vs = config_.friction_slip_speed_mps;
    // Wheel 0 is the left one (at +b/2 along `left`), wheel 1 the right one.
    std::array<Eigen::Vector2d, 2> arm;
    std::array<Eigen::Vector2d, 2> vp;
    Eigen::Vector2d error;  // setpoint - rim speed
    for (int i = 0; i < 2; ++i) {
      arm[i] = (i == 0 ? half_base : -half_base) * left;
      vp[i] = m.v + m.w * Eigen::Vector2d(-arm[i].y(), arm[i].x());
      error[i] = setpoint[i] - vp[i].dot(heading);
    }
    // The speed servo, with the cross term that makes the turning and the driving modes
    // respond with the same time constant m / 2K (so no wheel overshoots its setpoint).
    const double k = config_.wheel_servo_gain_nspm;
    const double mean = 0.5 * (error[0] + error[1]);
    const double diff = servo_cross_gain_ * (error[1] - error[0]);
    const Eigen::Vector2d traction(std::clamp(k * (mean - diff), -f_max, f_max),
                                   std::clamp(k * (mean + diff), -f_max, f_max));
    for (int i = 0; i < 2; ++i) {
      const double lateral = -lateral_max * soft_sign(vp[i].dot(left), vs);
      const Eigen::Vector2d f = traction[i] * heading + lateral * left;
      force += f;
      moment += cross2(arm[i], f);
    }
    std::array<ContactSample, kMaxContacts> samples;
    const std::size_t n = contacts(m, samples);
    for (std::size_t i = 0; i < n; ++i) {
      force += samples[i].force;
      moment += cross2(samples[i].prox.point - m.c, samples[i].force);
    }
  }

 private:
  Outline outline_;  // a copy: the caller's may go away
  RobotConfig config_;
  double servo_cross_gain_;
  SetpointRamp ramp_;
};

BaseMotion motion_of(const SimTK::MobilizedBody::Planar& base, const SimTK::State& s) {
  BaseMotion m;
  const SimTK::Vec2& xy = base.getTranslation(s);
  m.c = Eigen::Vector2d(xy[0], xy[1]);
  m.yaw = base.getAngle(s);
  const SimTK::SpatialVec& vel = base.getBodyVelocity(s);  // needs Stage::Velocity
  m.w = vel[0][2];
  m.v = Eigen::Vector2d(vel[1][0], vel[1][1]);
  return m;
}

class DriveAndContactForce : public SimTK::Force::Custom::Implementation {
 public:
  DriveAndContactForce(const RobotModel& model, const SimTK::MobilizedBody::Planar& base)
      : model_(model), base_(base) {}

  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>& /*particle_forces*/,
                 SimTK::Vector& /*mobility_forces*/) const override {
    const BaseMotion m = motion_of(base_, state);
    Eigen::Vector2d f;
    double moment = 0.0;
    model_.total_force(m, state.getTime(), f, moment);
    // Spatial force on the body at its origin (the disk centre), in Ground.
    body_forces[base_.getMobilizedBodyIndex()] +=
        SimTK::SpatialVec(SimTK::Vec3(0, 0, moment), SimTK::Vec3(f.x(), f.y(), 0));
  }

  // The contact springs store energy, but nothing here needs it reported.
  SimTK::Real calcPotentialEnergy(const SimTK::State& /*state*/) const override { return 0; }

 private:
  const RobotModel& model_;
  SimTK::MobilizedBody::Planar base_;
};

double wrap_angle(double a) {
  return std::remainder(a, 2.0 * M_PI);
}

}  // namespace

struct RobotSim::Impl {
  Impl(const Outline& outline, const RobotConfig& cfg)
      : model(outline, cfg), matter(system), forces(system) {
    const double r = cfg.radius_m;
    const double m = cfg.mass_kg;
    // Uniform disk: I_zz = m r^2 / 2 (the x and y terms are irrelevant in the plane).
    const SimTK::Body::Rigid body(SimTK::MassProperties(
        m, SimTK::Vec3(0), SimTK::Inertia(m * r * r / 4, m * r * r / 4, m * r * r / 2)));
    base = SimTK::MobilizedBody::Planar(matter.Ground(), body);
    // The subsystem owns the force element (and the implementation object).
    drive_and_contact = SimTK::Force::Custom(forces, new DriveAndContactForce(model, base));
    system.realizeTopology();
    state = system.getDefaultState();

    integrator = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system);
    integrator->setAccuracy(cfg.integrator_accuracy);
    integrator->setMaximumStepSize(cfg.integrator_max_step_s);
    integrator->setAllowInterpolation(false);
    integrator->setReturnEveryInternalStep(true);
    integrator->setInternalStepLimit(kMaxInternalStepsPerCall);

    step_contacts.reserve(kMaxContacts);
    previous_contacts.reserve(kMaxContacts);
    reports.reserve(2 * kMaxContacts);
  }

  // The State the integrator will continue from.
  const SimTK::State& current() const { return needs_init ? state : integrator->getState(); }

  void place(const Pose2& pose) {
    SimTK::State s = system.getDefaultState();
    s.setTime(current().getTime());
    base.setAngle(s, pose.yaw);
    base.setTranslation(s, SimTK::Vec2(pose.x, pose.y));
    s.updU() = 0.0;
    state = s;
    model.ramp() = SetpointRamp{};
    model.ramp().t0 = s.getTime();
    needs_init = true;
    step_contacts.clear();
    previous_contacts.clear();
    reports.clear();
    total_begun = 0;
  }

  void sample_contacts(const SimTK::State& s) {
    system.realize(s, SimTK::Stage::Velocity);
    const BaseMotion m = motion_of(base, s);
    std::array<ContactSample, kMaxContacts> samples;
    const std::size_t n = model.contacts(m, samples);
    for (std::size_t i = 0; i < n; ++i) {
      const ContactSample& c = samples[i];
      auto it = std::find_if(step_contacts.begin(), step_contacts.end(),
                             [&](const auto& r) { return r.surface_id == c.prox.surface_id; });
      if (it == step_contacts.end()) {
        step_contacts.emplace_back();
        it = step_contacts.end() - 1;
        it->surface_id = c.prox.surface_id;
        it->depth_m = -1.0;
      }
      if (c.depth > it->depth_m) {
        it->point = c.prox.point;
        it->normal = c.prox.normal;
        it->depth_m = c.depth;
        it->force_n = c.normal_force;
      }
    }
  }

  void finish_contact_reports() {
    reports.clear();
    for (ContactReport r : step_contacts) {
      const bool was = std::any_of(previous_contacts.begin(), previous_contacts.end(),
                                   [&](const auto& p) { return p.surface_id == r.surface_id; });
      r.phase = was ? ContactPhase::kOngoing : ContactPhase::kBegin;
      if (!was) {
        ++total_begun;
      }
      reports.push_back(r);
    }
    for (ContactReport p : previous_contacts) {
      const bool is = std::any_of(step_contacts.begin(), step_contacts.end(),
                                  [&](const auto& r) { return r.surface_id == p.surface_id; });
      if (is) {
        continue;
      }
      p.phase = ContactPhase::kEnd;
      p.depth_m = 0.0;
      p.force_n = 0.0;
      reports.push_back(p);
    }
    previous_contacts.swap(step_contacts);
    step_contacts.clear();
  }

  void advance_to(double target) {
    for (int guard = 0; integrator->getTime() < target; ++guard) {
      if (guard > kMaxInternalStepsPerCall) {
        throw std::runtime_error("the integrator made no progress at t = " +
                                 std::to_string(integrator->getTime()));
      }
      const double before = integrator->getTime();
      integrator->stepTo(target, target);
      if (integrator->getTime() > before) {  // not the StartOfContinuousInterval return
        ++internal_steps;
        sample_contacts(integrator->getState());
      }
    }
  }

  void step(double dt) {
    const double t_start = current().getTime();
    const double t_end = t_start + dt;
    if (needs_init) {
      // The command or the state changed outside the integrator: forces cached in the State
      // are stale, and so is everything the integrator learnt about the trajectory.
      state.invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
      integrator->initialize(state);
      needs_init = false;
    }
    step_contacts.clear();  // (left over if the previous step threw)
    sample_contacts(integrator->getState());
    const double ramp_end = model.ramp().end_time();
    try {
      if (ramp_end > t_start && ramp_end < t_end) {
        advance_to(ramp_end);
      }
      advance_to(t_end);
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("RobotSim::step: Simbody integration failed: ") +
                               e.what());
    }
    finish_contact_reports();
  }

  RobotModel model;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter;
  SimTK::GeneralForceSubsystem forces;
  SimTK::MobilizedBody::Planar base;
  SimTK::Force::Custom drive_and_contact;
  SimTK::State state;  // the start state while needs_init
  std::unique_ptr<SimTK::RungeKuttaMersonIntegrator> integrator;
  bool needs_init = true;
  double command_linear = 0.0;
  double command_angular = 0.0;
  std::uint64_t internal_steps = 0;

  std::vector<ContactReport> step_contacts;      // surfaces touched during this step
  std::vector<ContactReport> previous_contacts;  // ... during the previous one
  std::vector<ContactReport> reports;
  std::uint32_t total_begun = 0;
};

RobotSim::RobotSim(const Outline& outline, const RobotConfig& config, const Pose2& spawn) {
  validate(config);
  validate(spawn, "RobotSim spawn");
  impl_ = std::make_unique<Impl>(outline, config);
  impl_->place(spawn);
}

RobotSim::~RobotSim() = default;

void RobotSim::set_command(double linear_mps, double angular_rps) {
  if (!std::isfinite(linear_mps) || !std::isfinite(angular_rps)) {
    std::ostringstream os;
    os << "RobotSim::set_command: command must be finite, got linear " << linear_mps
       << " m/s, angular " << angular_rps << " rad/s";
    throw std::invalid_argument(os.str());
  }
  Impl& im = *impl_;
  if (linear_mps == im.command_linear && angular_rps == im.command_angular) {
    return;
  }
  im.command_linear = linear_mps;
  im.command_angular = angular_rps;

  const RobotConfig& c = im.model.config();
  const double half_base = 0.5 * c.wheel_base_m;
  Eigen::Vector2d target(linear_mps - angular_rps * half_base,
                         linear_mps + angular_rps * half_base);
  const double peak = target.cwiseAbs().maxCoeff();
  if (peak > c.max_wheel_speed_mps) {
    target *= c.max_wheel_speed_mps / peak;
  }

  const double now = im.current().getTime();
  SetpointRamp& ramp = im.model.ramp();
  const Eigen::Vector2d start = ramp.at(now);
  ramp.start = start;
  ramp.delta = target - start;
  ramp.t0 = now;
  ramp.duration = ramp.delta.cwiseAbs().maxCoeff() / c.max_wheel_accel_mps2;
  if (!im.needs_init) {
    im.state = im.integrator->getState();
    im.needs_init = true;
  }
}

void RobotSim::step(double dt_s) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    std::ostringstream os;
    os << "RobotSim::step: dt must be a positive finite number of seconds, got " << dt_s;
    throw std::invalid_argument(os.str());
  }
  impl_->step(dt_s);
}

double RobotSim::time() const {
  return impl_->current().getTime();
}

RobotState RobotSim::state() const {
  const Impl& im = *impl_;
  const SimTK::State& s = im.current();
  im.system.realize(s, SimTK::Stage::Velocity);
  const BaseMotion m = motion_of(im.base, s);
  const Eigen::Vector2d heading(std::cos(m.yaw), std::sin(m.yaw));
  const Eigen::Vector2d left(-heading.y(), heading.x());
  const double half_base = 0.5 * im.model.config().wheel_base_m;
  RobotState out;
  out.pose = Pose2{m.c.x(), m.c.y(), wrap_angle(m.yaw)};
  out.forward_mps = m.v.dot(heading);
  out.lateral_mps = m.v.dot(left);
  out.yaw_rate_rps = m.w;
  out.wheel_left_mps = out.forward_mps - m.w * half_base;
  out.wheel_right_mps = out.forward_mps + m.w * half_base;
  return out;
}

Eigen::Vector2d RobotSim::wheel_setpoints() const {
  return impl_->model.ramp().at(time());
}

const std::vector<ContactReport>& RobotSim::contacts() const {
  return impl_->reports;
}

std::uint32_t RobotSim::contacts_total() const {
  return impl_->total_begun;
}

std::uint64_t RobotSim::integrator_steps() const {
  return impl_->internal_steps;
}

void RobotSim::reset(const Pose2& pose) {
  validate(pose, "RobotSim::reset");
  impl_->command_linear = 0.0;
  impl_->command_angular = 0.0;
  impl_->place(pose);
}

const RobotConfig& RobotSim::config() const {
  return impl_->model.config();
}

}  // namespace bcnav::sim
