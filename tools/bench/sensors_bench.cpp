// Sensor benchmarks: camera frames per second and laser scans per second on built-in worlds.
// The robot turns and steps through the world's spawn poses, so frames are not all the same
// view. Run: bcnav-bench-sim --benchmark_filter='Camera|Laser'
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "sim_backend/sensors/camera.hpp"
#include "sim_backend/sensors/laser.hpp"
#include "sim_backend/world/outline.hpp"
#include "sim_backend/world/world_loader.hpp"

namespace {

using namespace bcnav::sim;

struct LoadedWorld {
  World world;
  Outline outline;
};

// Worlds are loaded once per process and kept, so loading is not timed.
const LoadedWorld& loaded(const std::string& name) {
  static std::vector<std::unique_ptr<LoadedWorld>> cache;
  for (const auto& w : cache) {
    if (w->world.name == name) {
      return *w;
    }
  }
  auto w = std::make_unique<LoadedWorld>();
  w->world = load_world(name);
  w->world.name = name;
  w->outline = make_outline(w->world);
  cache.push_back(std::move(w));
  return *cache.back();
}

// The i-th pose of a walk: the spawns in turn, each turned by a further 7 degrees.
Pose2 pose_at(const World& w, std::int64_t i) {
  Pose2 p = w.spawns[static_cast<std::size_t>(i) % w.spawns.size()];
  p.yaw += static_cast<double>(i % 360) * (7.0 * std::numbers::pi / 180.0);
  return p;
}

void BM_CameraFrame(benchmark::State& state, const char* world_name) {
  const LoadedWorld& lw = loaded(world_name);
  CameraConfig cfg;
  cfg.width = static_cast<int>(state.range(0));
  cfg.height = static_cast<int>(state.range(0));
  Camera cam(lw.world, lw.outline, cfg);
  std::vector<std::uint8_t> rgb(cam.bytes());
  std::int64_t i = 0;
  for (auto _ : state) {
    cam.render(pose_at(lw.world, i++), rgb);
    benchmark::DoNotOptimize(rgb.data());
    benchmark::ClobberMemory();
  }
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["segments"] = static_cast<double>(lw.outline.segments.size());
  state.counters["circles"] = static_cast<double>(lw.outline.circles.size());
}
BENCHMARK_CAPTURE(BM_CameraFrame, default_world, kDefaultWorld)
    ->Arg(256)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CameraFrame, train_pillars, "train_pillars")
    ->Arg(256)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CameraFrame, test_maze, "test_maze")->Arg(256)->Unit(benchmark::kMillisecond);

void BM_LaserScan(benchmark::State& state, const char* world_name) {
  const LoadedWorld& lw = loaded(world_name);
  LaserConfig cfg;
  cfg.rays = static_cast<int>(state.range(0));
  cfg.noise_std_m = 0.01;
  Laser laser(lw.outline, cfg);
  std::vector<float> ranges(static_cast<std::size_t>(cfg.rays));
  std::int64_t i = 0;
  for (auto _ : state) {
    laser.scan(pose_at(lw.world, i++), ranges);
    benchmark::DoNotOptimize(ranges.data());
    benchmark::ClobberMemory();
  }
  state.counters["scans/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_LaserScan, default_world, kDefaultWorld)
    ->Arg(24)
    ->Arg(360)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_LaserScan, test_maze, "test_maze")
    ->Arg(24)
    ->Arg(360)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
