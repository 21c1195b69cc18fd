// The Simbody robot: drive limits, wall contact and its reports, no tunnelling, determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim_backend/physics/robot.hpp"

namespace bcnav::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

OutlineSegment segment(double ax, double ay, double bx, double by, std::uint32_t id) {
  OutlineSegment s;
  s.a = Eigen::Vector2d(ax, ay);
  s.b = Eigen::Vector2d(bx, by);
  s.height = 2.5;
  s.surface_id = id;
  return s;
}

// A closed square room [-h, h]^2 with walls 0 (south), 1 (east), 2 (north), 3 (west).
Outline square_room(double h) {
  Outline o;
  o.segments.push_back(segment(-h, -h, h, -h, 0));
  o.segments.push_back(segment(h, -h, h, h, 1));
  o.segments.push_back(segment(h, h, -h, h, 2));
  o.segments.push_back(segment(-h, h, -h, -h, 3));
  return o;
}

double distance_to_segment(const Eigen::Vector2d& p, const OutlineSegment& s) {
  const Eigen::Vector2d ab = s.b - s.a;
  const double t = std::clamp((p - s.a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (s.a + t * ab)).norm();
}

// Distance from p to the nearest outline primitive (circles: to their rim, 0 inside).
double clearance(const Outline& o, const Eigen::Vector2d& p) {
  double d = std::numeric_limits<double>::infinity();
  for (const OutlineSegment& s : o.segments) {
    d = std::min(d, distance_to_segment(p, s));
  }
  for (const OutlineCircle& c : o.circles) {
    d = std::min(d, std::max(0.0, (p - c.center).norm() - c.radius));
  }
  return d;
}

Eigen::Vector2d centre(const RobotSim& sim) {
  const RobotState s = sim.state();
  return Eigen::Vector2d(s.pose.x, s.pose.y);
}

const Outline kEmpty{};

// ---------------------------------------------------------------------------------------------
// Drive

TEST(PhysicsDrive, ReachesCommandedSpeedWithinTheAccelerationLimit) {
  const RobotConfig cfg;
  RobotSim sim(kEmpty, cfg, Pose2{0, 0, 0});
  sim.set_command(0.8, 0.0);
  const double dt = 0.005;
  const double ramp_time = 0.8 / cfg.max_wheel_accel_mps2;  // 0.4 s
  double reached_at = -1.0;
  for (int i = 1; i <= 400; ++i) {
    sim.step(dt);
    const double t = sim.time();
    const RobotState s = sim.state();
    // Never faster than the acceleration limit allows (the servo lags its ramped setpoint).
    ASSERT_LE(s.forward_mps, cfg.max_wheel_accel_mps2 * t + 1e-9) << "t = " << t;
    ASSERT_LE(s.forward_mps, 0.8 + 1e-6) << "overshoot at t = " << t;
    EXPECT_NEAR(s.yaw_rate_rps, 0.0, 1e-9);
    EXPECT_NEAR(s.lateral_mps, 0.0, 1e-9);
    if (reached_at < 0 && s.forward_mps > 0.8 - 0.005) {
      reached_at = t;
    }
  }
  ASSERT_GT(reached_at, 0.0) << "never reached 0.8 m/s";
  EXPECT_GE(reached_at, ramp_time - 0.01);
  EXPECT_LE(reached_at, ramp_time + 0.15);
  EXPECT_NEAR(sim.state().forward_mps, 0.8, 1e-4);
  EXPECT_NEAR(sim.state().pose.y, 0.0, 1e-9);
}

TEST(PhysicsDrive, SetpointsRampAtTheAccelerationLimit) {
  const RobotConfig cfg;
  RobotSim sim(kEmpty, cfg, Pose2{0, 0, 0});
  sim.set_command(1.0, 0.0);
  sim.step(0.1);
  EXPECT_NEAR(sim.wheel_setpoints().x(), 0.2, 1e-12);
  EXPECT_NEAR(sim.wheel_setpoints().y(), 0.2, 1e-12);
  sim.step(0.5);
  EXPECT_DOUBLE_EQ(sim.wheel_setpoints().x(), 1.0);
  // From straight to a left turn: targets 0.7 and 1.1. The left wheel, with further to go,
  // changes at the limit; the right one in proportion, so both arrive together (0.15 s).
  sim.set_command(0.9, 1.0);
  sim.step(0.05);
  EXPECT_NEAR(sim.wheel_setpoints().x(), 0.9, 1e-12);
  EXPECT_NEAR(sim.wheel_setpoints().y(), 1.0 + 0.1 / 3.0, 1e-12);
  sim.step(0.05);
  EXPECT_NEAR(sim.wheel_setpoints().x(), 0.8, 1e-12);
  EXPECT_NEAR(sim.wheel_setpoints().y(), 1.0 + 0.2 / 3.0, 1e-12);
  sim.step(0.06);
  EXPECT_DOUBLE_EQ(sim.wheel_setpoints().x(), 0.7);
  EXPECT_DOUBLE_EQ(sim.wheel_setpoints().y(), 1.1);
}

TEST(PhysicsDrive, SaturatesAtTopSpeedWhenCommandedTwice) {
  const RobotConfig cfg;
  RobotSim sim(kEmpty, cfg, Pose2{0, 0, 0});
  sim.set_command(2.0 * cfg.max_wheel_speed_mps, 0.0);
  for (int i = 0; i < 300; ++i) {
    sim.step(0.01);
    const RobotState s = sim.state();
    ASSERT_LE(s.forward_mps, cfg.max_wheel_speed_mps + 1e-6);
  }
  EXPECT_NEAR(sim.state().forward_mps, cfg.max_wheel_speed_mps, 1e-4);
  EXPECT_DOUBLE_EQ(sim.wheel_setpoints().x(), cfg.max_wheel_speed_mps);
}

TEST(PhysicsDrive, SaturationKeepsTheCurvature) {
  const RobotConfig cfg;
  RobotSim sim(kEmpty, cfg, Pose2{0, 0, 0});
  // Wheels would need 0.8 and 1.6 m/s: both are scaled to 0.6 and 1.2.
  sim.set_command(1.2, 2.0);
  for (int i = 0; i < 100; ++i) {
    sim.step(0.02);
  }
  const RobotState s = sim.state();
  EXPECT_NEAR(s.wheel_left_mps, 0.6, 2e-3);
  EXPECT_NEAR(s.wheel_right_mps, 1.2, 2e-3);
  EXPECT_NEAR(s.yaw_rate_rps / s.forward_mps, 2.0 / 1.2, 1e-2);
}

TEST(PhysicsDrive, TurnsInPlaceAtTheCommandedYawRate) {
  const RobotConfig cfg;
  RobotSim sim(kEmpty, cfg, Pose2{1.0, 2.0, 0.5});
  sim.set_command(0.0, 1.0);
  for (int i = 0; i < 100; ++i) {
    sim.step(0.01);
  }
  const RobotState s = sim.state();
  EXPECT_NEAR(s.yaw_rate_rps, 1.0, 1e-4);
  EXPECT_NEAR(s.wheel_left_mps, -0.5 * cfg.wheel_base_m, 1e-4);
  EXPECT_NEAR(s.wheel_right_mps, 0.5 * cfg.wheel_base_m, 1e-4);
  EXPECT_NEAR(s.forward_mps, 0.0, 1e-9);
  EXPECT_NEAR(s.pose.x, 1.0, 1e-9);
  EXPECT_NEAR(s.pose.y, 2.0, 1e-9);
  // 1 s at 1 rad/s, less the lag of the 0.1 s ramp and the servo (a few hundredths).
  EXPECT_NEAR(s.pose.yaw, 0.5 + 1.0, 0.1);
  EXPECT_GT(s.pose.yaw, 0.5 + 0.85);
}

TEST(PhysicsDrive, WheelSpeedsNeverExceedTheLimit) {
  const RobotConfig cfg;
  RobotSim sim(kEmpty, cfg, Pose2{0, 0, 0});
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> v(-2.5, 2.5);
  std::uniform_real_distribution<double> w(-8.0, 8.0);
  double worst = 0.0;
  for (int i = 0; i < 3000; ++i) {
    if (i % 37 == 0) {
      sim.set_command(v(rng), w(rng));
    }
    sim.step(0.01);
    const RobotState s = sim.state();
    worst = std::max({worst, std::abs(s.wheel_left_mps), std::abs(s.wheel_right_mps)});
    ASSERT_LE(std::abs(sim.wheel_setpoints().x()), cfg.max_wheel_speed_mps);
    ASSERT_LE(std::abs(sim.wheel_setpoints().y()), cfg.max_wheel_speed_mps);
  }
  EXPECT_LE(worst, cfg.max_wheel_speed_mps * (1.0 + 1e-6));
  EXPECT_GT(worst, cfg.max_wheel_speed_mps * 0.98);  // the commands did reach the limit
}

// The free-space dynamics are linear while the motors stay below their torque limit: both
// the mean rim speed v and the yaw rate w follow their setpoints with the time constant
// tau = m / 2K. Integrating that with tiny steps checks the drive model, and that each new
// command reaches the integrator (which caches the state it works on).
TEST(PhysicsDrive, TracksTheServoModelAcrossCommandChanges) {
  const RobotConfig cfg;
  RobotSim sim(kEmpty, cfg, Pose2{0, 0, 0});
  const double tau = cfg.mass_kg / (2.0 * cfg.wheel_servo_gain_nspm);
  const double half_base = 0.5 * cfg.wheel_base_m;
  const double a = cfg.max_wheel_accel_mps2;

  struct Cmd {
    double v, w, from;
  };
  const std::vector<Cmd> cmds = {
      {0.6, 0.0, 0.0}, {0.2, 0.0, 0.5}, {0.2, 1.0, 0.8}, {0.0, -0.5, 1.3}, {0.3, 0.3, 1.62}};
  // The reference ramp of the rim setpoints (left, right).
  double l0 = 0, r0 = 0, dl = 0, dr = 0, t0 = 0, dur = 0;
  auto setpoint = [&](double t) {
    const double f = dur > 0 ? std::clamp((t - t0) / dur, 0.0, 1.0) : 1.0;
    return std::pair<double, double>{l0 + f * dl, r0 + f * dr};
  };
  auto deriv = [&](double vv, double ww, std::pair<double, double> s) {
    return std::pair<double, double>{(0.5 * (s.first + s.second) - vv) / tau,
                                     ((s.second - s.first) / (2 * half_base) - ww) / tau};
  };
  double v = 0, w = 0, t_ref = 0;
  std::size_t next = 0;
  for (int step = 0; step < 200; ++step) {
    const double now = sim.time();
    if (next < cmds.size() && now >= cmds[next].from - 1e-9) {
      const Cmd& c = cmds[next++];
      sim.set_command(c.v, c.w);
      const auto s0 = setpoint(now);
      l0 = s0.first;
      r0 = s0.second;
      dl = c.v - c.w * half_base - l0;
      dr = c.v + c.w * half_base - r0;
      t0 = now;
      dur = std::max(std::abs(dl), std::abs(dr)) / a;
    }
    sim.step(0.01);
    const double t_end = sim.time();
    while (t_ref < t_end - 1e-12) {  // RK4 at 1e-5 s
      const double h = std::min(1e-5, t_end - t_ref);
      const auto k1 = deriv(v, w, setpoint(t_ref));
      const auto k2 = deriv(v + h / 2 * k1.first, w + h / 2 * k1.second, setpoint(t_ref + h / 2));
      const auto k3 = deriv(v + h / 2 * k2.first, w + h / 2 * k2.second, setpoint(t_ref + h / 2));
      const auto k4 = deriv(v + h * k3.first, w + h * k3.second, setpoint(t_ref + h));
      v += h / 6 * (k1.first + 2 * k2.first + 2 * k3.first + k4.first);
      w += h / 6 * (k1.second + 2 * k2.second + 2 * k3.second + k4.second);
      t_ref += h;
    }
    const RobotState s = sim.state();
    ASSERT_NEAR(s.forward_mps, v, 1e-4) << "t = " << t_end;
    ASSERT_NEAR(s.yaw_rate_rps, w, 1e-4) << "t = " << t_end;
  }
  EXPECT_EQ(next, cmds.size());
  EXPECT_NEAR(sim.state().forward_mps, 0.3, 1e-3);
  EXPECT_NEAR(sim.state().yaw_rate_rps, 0.3, 1e-3);
}

// ---------------------------------------------------------------------------------------------
// Contact

TEST(PhysicsContact, StopsAtAWallAndReportsBeginOngoingEnd) {
  Outline o;
  o.segments.push_back(segment(2.0, -3.0, 2.0, 3.0, 7));
  const RobotConfig cfg;
  RobotSim sim(o, cfg, Pose2{0, 0.1, 0});
  sim.set_command(0.5, 0.0);
  std::vector<ContactReport> seen;
  for (int i = 0; i < 120; ++i) {  // 6 s: reaches the wall after ~3.6 s
    sim.step(0.05);
    for (const ContactReport& r : sim.contacts()) {
      seen.push_back(r);
    }
    if (!seen.empty()) {
      ASSERT_EQ(sim.contacts().size(), 1u) << "t = " << sim.time();
      EXPECT_EQ(sim.contacts()[0].phase,
                seen.size() == 1 ? ContactPhase::kBegin : ContactPhase::kOngoing)
          << "t = " << sim.time();
    }
  }
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(sim.contacts_total(), 1u);
  const ContactReport& first = seen.front();
  EXPECT_EQ(first.surface_id, 7u);
  EXPECT_NEAR(first.point.x(), 2.0, 1e-12);
  EXPECT_NEAR(first.point.y(), 0.1, 1e-6);
  EXPECT_NEAR(first.normal.x(), -1.0, 1e-9);
  EXPECT_NEAR(first.normal.y(), 0.0, 1e-6);
  EXPECT_GT(first.depth_m, 0.0);
  EXPECT_LT(first.depth_m, 0.01);

  // Pushing with both motors at their torque limit against the spring: depth = F / k.
  const double push = 2.0 * cfg.max_wheel_torque_nm / cfg.wheel_radius_m;
  const double depth = push / cfg.contact_stiffness_npm;
  const RobotState s = sim.state();
  EXPECT_NEAR(s.pose.x, 2.0 - cfg.radius_m + depth, 2e-5);
  EXPECT_NEAR(s.forward_mps, 0.0, 1e-3);
  const ContactReport& last = seen.back();
  EXPECT_EQ(last.phase, ContactPhase::kOngoing);
  EXPECT_NEAR(last.depth_m, depth, 2e-5);
  EXPECT_NEAR(last.force_n, push, 2.0);
  EXPECT_NEAR(last.point.y(), 0.1, 1e-6);

  // Back off: exactly one End, then silence.
  sim.set_command(-0.5, 0.0);
  int ends = 0;
  for (int i = 0; i < 20; ++i) {
    sim.step(0.05);
    for (const ContactReport& r : sim.contacts()) {
      if (r.phase == ContactPhase::kEnd) {
        ++ends;
        EXPECT_EQ(r.surface_id, 7u);
        EXPECT_NEAR(r.normal.x(), -1.0, 1e-9);
        EXPECT_GT(2.0 - centre(sim).x(), cfg.radius_m);
      } else {
        EXPECT_EQ(r.phase, ContactPhase::kOngoing);
        EXPECT_EQ(ends, 0);
      }
    }
  }
  EXPECT_EQ(ends, 1);
  EXPECT_TRUE(sim.contacts().empty());
  EXPECT_EQ(sim.contacts_total(), 1u);
}

TEST(PhysicsContact, ReportsACylinderWithItsPointAndNormal) {
  Outline o;
  OutlineCircle c;
  c.center = Eigen::Vector2d(2.0, 2.0);
  c.radius = 0.3;
  c.surface_id = 3;
  o.circles.push_back(c);
  RobotSim sim(o, RobotConfig{}, Pose2{0, 0, kPi / 4});
  sim.set_command(0.6, 0.0);
  const ContactReport* hit = nullptr;
  for (int i = 0; i < 200 && hit == nullptr; ++i) {
    sim.step(0.05);
    if (!sim.contacts().empty()) {
      hit = &sim.contacts()[0];
    }
  }
  ASSERT_NE(hit, nullptr);
  EXPECT_EQ(hit->phase, ContactPhase::kBegin);
  EXPECT_EQ(hit->surface_id, 3u);
  const double s = std::sqrt(0.5);
  EXPECT_NEAR(hit->normal.x(), -s, 1e-6);
  EXPECT_NEAR(hit->normal.y(), -s, 1e-6);
  EXPECT_NEAR(hit->point.x(), 2.0 - 0.3 * s, 1e-6);
  EXPECT_NEAR(hit->point.y(), 2.0 - 0.3 * s, 1e-6);
}

// A box corner is the closest point of two of its sides: the contact there is counted once,
// so the robot pushing at the corner sinks in by F / k, not F / 2k, and one report names it.
TEST(PhysicsContact, ConvexCornerIsOneContact) {
  Outline o;
  o.segments.push_back(segment(2.0, 2.0, 3.0, 2.0, 5));
  o.segments.push_back(segment(2.0, 3.0, 2.0, 2.0, 5));
  o.segments.push_back(segment(3.0, 2.0, 3.0, 3.0, 5));
  o.segments.push_back(segment(3.0, 3.0, 2.0, 3.0, 5));
  const RobotConfig cfg;
  RobotSim sim(o, cfg, Pose2{0, 0, kPi / 4});
  sim.set_command(0.5, 0.0);
  for (int i = 0; i < 200; ++i) {
    sim.step(0.05);
  }
  ASSERT_EQ(sim.contacts().size(), 1u);
  EXPECT_EQ(sim.contacts()[0].surface_id, 5u);
  const double push = 2.0 * cfg.max_wheel_torque_nm / cfg.wheel_radius_m;
  EXPECT_NEAR(sim.contacts()[0].depth_m, push / cfg.contact_stiffness_npm, 2e-5);
  EXPECT_NEAR((centre(sim) - Eigen::Vector2d(2, 2)).norm(),
              cfg.radius_m - push / cfg.contact_stiffness_npm, 2e-5);
}

// ---------------------------------------------------------------------------------------------
// No tunnelling. States are checked every 10 ms; at 2.4 m/s the robot moves 24 mm between
// checks, so a centre kept 0.5 radius (125 mm) from every wall at every check cannot have
// crossed one in between.

struct Drive {
  Pose2 start;
  double linear = 0.0;
  double angular = 0.0;
};

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Whether the centre's move p -> q passes through the segment.
bool crosses(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const OutlineSegment& s) {
  const Eigen::Vector2d d = q - p;
  const Eigen::Vector2d e = s.b - s.a;
  const double denom = cross2(d, e);
  if (denom == 0.0) {
    return false;
  }
  const double t = cross2(s.a - p, e) / denom;
  const double u = cross2(s.a - p, d) / denom;
  return t >= 0.0 && t <= 1.0 && u >= 0.0 && u <= 1.0;
}

// Drives for `seconds`; returns the smallest clearance of the centre seen, and fails if the
// centre ever moves through a wall.
double drive_and_watch(const Outline& o, const RobotConfig& cfg, const Drive& d, double seconds) {
  RobotSim sim(o, cfg, d.start);
  sim.set_command(d.linear, d.angular);
  double worst = std::numeric_limits<double>::infinity();
  Eigen::Vector2d previous = centre(sim);
  const int n = static_cast<int>(std::lround(seconds / 0.01));
  for (int i = 0; i < n; ++i) {
    sim.step(0.01);
    const Eigen::Vector2d c = centre(sim);
    worst = std::min(worst, clearance(o, c));
    for (const OutlineSegment& s : o.segments) {
      EXPECT_FALSE(crosses(previous, c, s)) << "through wall " << s.surface_id;
    }
    previous = c;
  }
  return worst;
}

RobotConfig fast_config() {
  RobotConfig cfg;
  cfg.max_wheel_speed_mps = 2.4;
  return cfg;
}

TEST(PhysicsNoTunnelling, IntoACornerAtTwiceTopSpeed) {
  const Outline room = square_room(3.0);
  const RobotConfig cfg;
  for (const Drive& d : {Drive{{0, 0, kPi / 4}, 2.4, 0.0}, Drive{{0, 0, kPi / 4}, 2.4, 0.7},
                         Drive{{-1, -1, kPi / 4 + 0.1}, 2.4, -0.3}}) {
    const double worst = drive_and_watch(room, cfg, d, 6.0);
    EXPECT_GT(worst, 0.5 * cfg.radius_m) << "yaw " << d.start.yaw << " w " << d.angular;
    EXPECT_LT(worst, cfg.radius_m) << "never reached the walls";
  }
}

TEST(PhysicsNoTunnelling, FastRobotStraightAtAWallAndIntoACorner) {
  const Outline room = square_room(3.0);
  const RobotConfig cfg = fast_config();
  for (const Drive& d :
       {Drive{{0, 0, 0}, 2.4, 0.0}, Drive{{0, 0, 0}, 4.8, 0.0}, Drive{{0, 0, kPi / 4}, 4.8, 0.0},
        Drive{{0, 0, -3 * kPi / 4}, 4.8, 0.4}, Drive{{0, 0, kPi / 2}, -4.8, 0.0}}) {
    const double worst = drive_and_watch(room, cfg, d, 6.0);
    EXPECT_GT(worst, 0.5 * cfg.radius_m) << "yaw " << d.start.yaw << " v " << d.linear;
    EXPECT_LT(worst, cfg.radius_m) << "never reached the walls";
  }
}

TEST(PhysicsNoTunnelling, ThinFreeStandingWallAtAnAngle) {
  Outline o;
  o.segments.push_back(segment(2.0, -1.0, 2.0, 1.0, 0));
  for (const RobotConfig& cfg : {RobotConfig{}, fast_config()}) {
    // At its face from shallow and steep angles, and at its end.
    for (const Drive& d : {Drive{{0, -0.8, 0.35}, 4.8, 0.0}, Drive{{0, 0.5, -0.15}, 4.8, 0.0},
                           Drive{{1.0, -1.2, 1.0}, 4.8, 0.0}, Drive{{0, 0, 0.45}, 4.8, 0.0},
                           Drive{{0, -1.0, 0.0}, 4.8, 0.05}}) {
      RobotSim sim(o, cfg, d.start);
      sim.set_command(d.linear, d.angular);
      double worst = std::numeric_limits<double>::infinity();
      Eigen::Vector2d previous = centre(sim);
      for (int i = 0; i < 400; ++i) {
        sim.step(0.01);
        const Eigen::Vector2d c = centre(sim);
        worst = std::min(worst, clearance(o, c));
        ASSERT_FALSE(crosses(previous, c, o.segments[0])) << "crossed at t = " << sim.time();
        previous = c;
      }
      EXPECT_GT(worst, 0.5 * cfg.radius_m) << "top " << cfg.max_wheel_speed_mps << " start y "
                                           << d.start.y << " yaw " << d.start.yaw;
      EXPECT_LT(worst, cfg.radius_m) << "never touched the wall";
    }
  }
}

Outline furnished_room() {
  Outline o = square_room(3.0);
  o.segments.push_back(segment(0.0, -1.0, 0.0, 1.5, 4));  // free-standing partition
  // A box, 0.8 x 0.6, its sides one surface.
  o.segments.push_back(segment(-2.0, 1.0, -1.2, 1.0, 5));
  o.segments.push_back(segment(-1.2, 1.0, -1.2, 1.6, 5));
  o.segments.push_back(segment(-1.2, 1.6, -2.0, 1.6, 5));
  o.segments.push_back(segment(-2.0, 1.6, -2.0, 1.0, 5));
  OutlineCircle pillar;
  pillar.center = Eigen::Vector2d(1.5, 1.5);
  pillar.radius = 0.3;
  pillar.surface_id = 6;
  o.circles.push_back(pillar);
  return o;
}

void random_drive(RobotSim& sim, std::uint32_t seed, int steps, std::vector<RobotState>* states,
                  std::vector<ContactReport>* reports, double* worst, const Outline* o) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> v(-2.4, 2.4);
  std::uniform_real_distribution<double> w(-3.0, 3.0);
  for (int i = 0; i < steps; ++i) {
    if (i % 10 == 0) {
      sim.set_command(v(rng), w(rng));
    }
    sim.step(0.05);
    if (states) {
      states->push_back(sim.state());
    }
    if (reports) {
      reports->insert(reports->end(), sim.contacts().begin(), sim.contacts().end());
    }
    if (worst) {
      *worst = std::min(*worst, clearance(*o, centre(sim)));
    }
  }
}

TEST(PhysicsNoTunnelling, StaysInAClosedRoomUnderRandomCommands) {
  const Outline o = furnished_room();
  const RobotConfig cfg;
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    RobotSim sim(o, cfg, Pose2{-1.5, -1.5, 0.3});
    double worst = std::numeric_limits<double>::infinity();
    std::vector<RobotState> states;
    random_drive(sim, seed, 1200, &states, nullptr, &worst, &o);  // 60 s
    EXPECT_GT(worst, 0.5 * cfg.radius_m) << "seed " << seed;
    for (const RobotState& s : states) {
      ASSERT_LT(std::abs(s.pose.x), 3.0) << "seed " << seed;
      ASSERT_LT(std::abs(s.pose.y), 3.0) << "seed " << seed;
      ASSERT_TRUE(std::isfinite(s.forward_mps) && std::isfinite(s.yaw_rate_rps));
    }
    EXPECT_GT(sim.contacts_total(), 0u) << "seed " << seed << ": never touched anything";
  }
}

// ---------------------------------------------------------------------------------------------
// Time, determinism, reset, bad input

TEST(PhysicsSim, StepAdvancesExactlyDt) {
  RobotSim sim(kEmpty, RobotConfig{}, Pose2{0, 0, 0});
  double expected = 0.0;
  for (int i = 0; i < 50; ++i) {
    if (i % 7 == 0) {
      sim.set_command(0.1 * i, 0.0);
    }
    const double dt = i % 3 == 0 ? 0.05 : 0.0137;
    sim.step(dt);
    expected += dt;
    ASSERT_EQ(sim.time(), expected);
  }
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

bool same_bits(const RobotState& a, const RobotState& b) {
  return same_bits(a.pose.x, b.pose.x) && same_bits(a.pose.y, b.pose.y) &&
         same_bits(a.pose.yaw, b.pose.yaw) && same_bits(a.forward_mps, b.forward_mps) &&
         same_bits(a.lateral_mps, b.lateral_mps) && same_bits(a.yaw_rate_rps, b.yaw_rate_rps) &&
         same_bits(a.wheel_left_mps, b.wheel_left_mps) &&
         same_bits(a.wheel_right_mps, b.wheel_right_mps);
}

TEST(PhysicsSim, SameCommandsGiveBitIdenticalStates) {
  const Outline o = furnished_room();
  std::vector<RobotState> s1, s2;
  std::vector<ContactReport> r1, r2;
  RobotSim a(o, RobotConfig{}, Pose2{-1.5, -1.5, 0.3});
  RobotSim b(o, RobotConfig{}, Pose2{-1.5, -1.5, 0.3});
  random_drive(a, 9, 400, &s1, &r1, nullptr, nullptr);
  random_drive(b, 9, 400, &s2, &r2, nullptr, nullptr);
  ASSERT_EQ(s1.size(), s2.size());
  for (std::size_t i = 0; i < s1.size(); ++i) {
    ASSERT_TRUE(same_bits(s1[i], s2[i])) << i;
  }
  ASSERT_EQ(r1.size(), r2.size());
  ASSERT_FALSE(r1.empty());
  for (std::size_t i = 0; i < r1.size(); ++i) {
    EXPECT_EQ(r1[i].phase, r2[i].phase);
    EXPECT_EQ(r1[i].surface_id, r2[i].surface_id);
    EXPECT_TRUE(same_bits(r1[i].point.x(), r2[i].point.x()));
    EXPECT_TRUE(same_bits(r1[i].point.y(), r2[i].point.y()));
    EXPECT_TRUE(same_bits(r1[i].depth_m, r2[i].depth_m));
    EXPECT_TRUE(same_bits(r1[i].force_n, r2[i].force_n));
  }
  EXPECT_EQ(a.contacts_total(), b.contacts_total());
  EXPECT_EQ(a.integrator_steps(), b.integrator_steps());
}

TEST(PhysicsSim, ResetStopsTheRobotAndForgetsContacts) {
  Outline o;
  o.segments.push_back(segment(2.0, -3.0, 2.0, 3.0, 7));
  RobotSim sim(o, RobotConfig{}, Pose2{0, 0, 0});
  sim.set_command(1.0, 0.2);
  for (int i = 0; i < 100 && sim.contacts_total() == 0; ++i) {
    sim.step(0.05);
  }
  ASSERT_EQ(sim.contacts_total(), 1u);
  const double t = sim.time();

  sim.reset(Pose2{-1.0, 0.5, 1.0});
  EXPECT_EQ(sim.time(), t);  // the clock keeps running
  EXPECT_EQ(sim.contacts_total(), 0u);
  EXPECT_TRUE(sim.contacts().empty());
  EXPECT_EQ(sim.wheel_setpoints(), Eigen::Vector2d(0, 0));
  RobotState s = sim.state();
  EXPECT_EQ(s.pose.x, -1.0);
  EXPECT_EQ(s.pose.y, 0.5);
  EXPECT_EQ(s.pose.yaw, 1.0);
  EXPECT_EQ(s.forward_mps, 0.0);
  EXPECT_EQ(s.yaw_rate_rps, 0.0);

  // The old command is gone: the robot stays put.
  for (int i = 0; i < 10; ++i) {
    sim.step(0.05);
  }
  s = sim.state();
  EXPECT_EQ(s.pose.x, -1.0);
  EXPECT_EQ(s.pose.y, 0.5);
  EXPECT_TRUE(sim.contacts().empty());
  // And it drives again from rest.
  sim.set_command(0.4, 0.0);
  sim.step(0.1);
  EXPECT_GT(sim.state().forward_mps, 0.0);
  EXPECT_LE(sim.state().forward_mps, 0.2 + 1e-9);
}

TEST(PhysicsSim, RefusesBadInputNamingIt) {
  RobotSim sim(kEmpty, RobotConfig{}, Pose2{0, 0, 0});
  EXPECT_THROW(sim.set_command(std::nan(""), 0.0), std::invalid_argument);
  EXPECT_THROW(sim.set_command(0.0, std::numeric_limits<double>::infinity()),
               std::invalid_argument);
  EXPECT_THROW(sim.step(0.0), std::invalid_argument);
  EXPECT_THROW(sim.step(-0.05), std::invalid_argument);
  EXPECT_THROW(sim.step(std::nan("")), std::invalid_argument);
  EXPECT_THROW(sim.reset(Pose2{0, std::nan(""), 0}), std::invalid_argument);

  auto message = [](const RobotConfig& cfg) -> std::string {
    try {
      RobotSim bad(kEmpty, cfg, Pose2{0, 0, 0});
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  RobotConfig cfg;
  cfg.mass_kg = 0.0;
  EXPECT_NE(message(cfg).find("mass_kg"), std::string::npos) << message(cfg);
  cfg = RobotConfig{};
  cfg.contact_stiffness_npm = -1.0;
  EXPECT_NE(message(cfg).find("contact_stiffness_npm"), std::string::npos);
  cfg = RobotConfig{};
  cfg.wheel_base_m = 0.6;
  EXPECT_NE(message(cfg).find("wheel_base_m"), std::string::npos);
  // The robot still works after refusing input.
  sim.set_command(0.5, 0.0);
  sim.step(0.05);
  EXPECT_GT(sim.state().forward_mps, 0.0);
}

}  // namespace
}  // namespace bcnav::sim
