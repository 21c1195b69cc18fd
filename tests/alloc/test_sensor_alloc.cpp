// The simulated sensors allocate nothing per reading: a laser scan and a camera frame in the
// built-in worlds, after construction, touch no heap. Own binary, label alloc, no sanitizers
// (this binary replaces the global operator new).
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "sim_backend/sensors/camera.hpp"
#include "sim_backend/sensors/laser.hpp"
#include "sim_backend/world/world_loader.hpp"
#include "tests/support/alloc_counter.hpp"

namespace bcnav::sim {
namespace {

TEST(SensorAlloc, TheHookSeesAnAllocation) {
  const std::size_t before = test::heap_allocations();
  auto p = std::make_unique<std::vector<int>>(100);
  EXPECT_GE(test::heap_allocations(), before + 2);  // the vector object and its storage
}

class SensorAllocInWorld : public ::testing::TestWithParam<const char*> {};

TEST_P(SensorAllocInWorld, ScansAndFramesAllocateNothing) {
  const World world = load_world(GetParam());
  const Outline outline = make_outline(world);
  LaserConfig lc;
  lc.rays = 360;
  lc.noise_std_m = 0.01;
  Laser laser(outline, lc);
  CameraConfig cc;
  cc.noise_std = 2.0;
  Camera camera(world, outline, cc);
  std::vector<float> ranges(360);
  std::vector<std::uint8_t> rgb(camera.bytes());
  for (const Pose2& p : world.spawns) {  // warm-up
    laser.scan(p, ranges);
    camera.render(p, rgb);
  }
  const std::size_t before = test::heap_allocations();
  for (int turn = 0; turn < 8; ++turn) {
    for (const Pose2& s : world.spawns) {
      const Pose2 p{s.x, s.y, s.yaw + turn * 0.785};
      laser.scan(p, ranges);
      camera.render(p, rgb);
    }
  }
  EXPECT_EQ(test::heap_allocations(), before);
}

INSTANTIATE_TEST_SUITE_P(BuiltinWorlds, SensorAllocInWorld,
                         ::testing::Values("train_open_square", "train_pillars", "test_maze",
                                           "test_boxes_room"));

}  // namespace
}  // namespace bcnav::sim
