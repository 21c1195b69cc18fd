// The sensors on every built-in world, from every spawn pose: the laser sees a closed world and
// the camera renders a deterministic, non-trivial picture.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "sim_backend/sensors/camera.hpp"
#include "sim_backend/sensors/laser.hpp"
#include "sim_backend/world/world_loader.hpp"
#include "tests/unit/sensors/sensor_test_worlds.hpp"

namespace bcnav::sim {
namespace {

TEST(BuiltinWorlds, LaserAndCameraFromEverySpawn) {
  const std::vector<std::string> names = builtin_world_names();
  ASSERT_FALSE(names.empty()) << "no worlds in " << worlds_dir();
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const World w = load_world(name);
    const Outline o = make_outline(w);
    LaserConfig lc;
    lc.rays = 360;
    lc.range_max_m = 100.0;
    lc.forward_m = 0.0;
    Laser laser(o, lc);
    Camera cam(w, o, CameraConfig{});
    std::vector<float> ranges(360);
    std::vector<std::uint8_t> img(cam.bytes()), again(cam.bytes());
    for (std::size_t s = 0; s < w.spawns.size(); ++s) {
      SCOPED_TRACE("spawn " + std::to_string(s));
      laser.scan(w.spawns[s], ranges);
      for (int i = 0; i < lc.rays; ++i) {
        ASSERT_LT(ranges[i], lc.range_max_m) << "ray " << i << " leaves the world";
        ASSERT_GT(ranges[i], 0.2) << "ray " << i;
      }
      cam.render(w.spawns[s], img);
      cam.render(w.spawns[s], again);
      EXPECT_EQ(test::image_hash(img), test::image_hash(again));
      double sum = 0.0, sum2 = 0.0;
      for (std::uint8_t v : img) {
        sum += v;
        sum2 += static_cast<double>(v) * v;
      }
      const double n = static_cast<double>(img.size());
      const double mean = sum / n;
      EXPECT_GT(mean, 20.0);
      EXPECT_LT(mean, 235.0);
      EXPECT_GT(std::sqrt(sum2 / n - mean * mean), 5.0) << "a featureless image";
    }
  }
}

}  // namespace
}  // namespace bcnav::sim
