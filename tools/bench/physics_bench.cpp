// Physics steps per second: one iteration is one 50 ms control period of RobotSim::step().
//
//   open_room             driving a steady circle in a 10 m room, the command held
//   open_room_new_command the same, with a new command every period (the integrator is
//                         re-initialised each time, as when the controller keeps steering)
//   pushing_wall          both motors at their torque limit against a wall (contact active)
//
// Counters: steps/s (control periods per second), sim/real (simulated seconds per wall-clock
// second: the real-time factor of the physics alone), integ_steps/period and integ_steps/s
// (internal Runge-Kutta-Merson steps).
#include <benchmark/benchmark.h>

#include <cstdint>

#include "sim_backend/physics/robot.hpp"

namespace bcnav::sim {
namespace {

constexpr double kControlPeriodS = 0.05;

enum class Scene { kOpen, kOpenNewCommand, kPushingWall };

Outline room(double half) {
  Outline o;
  const Eigen::Vector2d c[4] = {{-half, -half}, {half, -half}, {half, half}, {-half, half}};
  for (std::uint32_t i = 0; i < 4; ++i) {
    OutlineSegment s;
    s.a = c[i];
    s.b = c[(i + 1) % 4];
    s.height = 2.5;
    s.surface_id = i;
    o.segments.push_back(s);
  }
  return o;
}

void BM_PhysicsStep(benchmark::State& state, Scene scene) {
  const Outline outline = room(5.0);
  const RobotConfig cfg;
  const Pose2 spawn = scene == Scene::kPushingWall ? Pose2{4.0, 0.0, 0.0} : Pose2{0.0, -1.6, 0.0};
  RobotSim sim(outline, cfg, spawn);
  // A 1.6 m circle about the room's centre: never near a wall.
  sim.set_command(0.8, 0.5);
  if (scene == Scene::kPushingWall) {
    sim.set_command(0.8, 0.0);
  }
  for (int i = 0; i < 40; ++i) {  // 2 s: up to speed, or at the wall
    sim.step(kControlPeriodS);
  }
  if (scene == Scene::kPushingWall && sim.contacts().empty()) {
    state.SkipWithError("the robot is not touching the wall");
    return;
  }

  const std::uint64_t steps_before = sim.integrator_steps();
  std::int64_t periods = 0;
  for (auto _ : state) {
    if (scene == Scene::kOpenNewCommand) {
      sim.set_command(0.8, periods % 2 == 0 ? 0.45 : 0.5);
    }
    sim.step(kControlPeriodS);
    benchmark::DoNotOptimize(sim.state());
    ++periods;
  }
  const double integ = static_cast<double>(sim.integrator_steps() - steps_before);
  const double n = static_cast<double>(periods);
  state.counters["steps/s"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
  state.counters["sim/real"] = benchmark::Counter(n * kControlPeriodS, benchmark::Counter::kIsRate);
  state.counters["integ_steps/period"] = benchmark::Counter(periods > 0 ? integ / n : 0.0);
  state.counters["integ_steps/s"] = benchmark::Counter(integ, benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(BM_PhysicsStep, open_room, Scene::kOpen)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PhysicsStep, open_room_new_command, Scene::kOpenNewCommand)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PhysicsStep, pushing_wall, Scene::kPushingWall)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace bcnav::sim
