// The sensors over a fuzzed world (world_sense.hpp): laser and camera from a few poses.
#include "tests/fuzz/world_sense.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <sstream>
#include <vector>

#include "sim_backend/sensors/camera.hpp"
#include "sim_backend/sensors/laser.hpp"
#include "sim_backend/world/outline.hpp"

namespace bcnav::test {

namespace {

std::string where(const sim::Pose2& p) {
  std::ostringstream os;
  os.precision(17);
  os << "pose (" << p.x << ", " << p.y << ", " << p.yaw << ")";
  return os.str();
}

}  // namespace

std::string sense_world(const sim::World& world) {
  const sim::Outline outline = sim::make_outline(world);
  std::vector<sim::Pose2> poses;
  for (std::size_t i = 0; i < std::min<std::size_t>(world.spawns.size(), 3); ++i) {
    poses.push_back(world.spawns[i]);
  }
  const Eigen::Vector4d b = world.bounds();
  for (int k = 0; k < 4; ++k) {
    if (!std::isfinite(b[k])) {
      return "the world's bounds are not finite";
    }
  }
  poses.push_back({0.5 * (b[0] + b[2]), 0.5 * (b[1] + b[3]), 0.7});
  poses.push_back({b[0], b[1], 2.0});
  poses.push_back({b[2], b[3], -2.5});

  try {
    sim::LaserConfig lc;
    lc.rays = 36;
    lc.range_max_m = 30.0;
    lc.noise_std_m = 0.01;
    sim::Laser laser(outline, lc);
    std::vector<float> ranges(static_cast<std::size_t>(lc.rays));

    sim::CameraConfig cc;
    cc.width = 24;
    cc.height = 16;
    cc.noise_std = 2.0;
    sim::Camera camera(world, outline, cc);
    sim::Camera again(world, outline, cc);
    std::vector<std::uint8_t> rgb(camera.bytes());
    std::vector<std::uint8_t> rgb2(camera.bytes());

    for (const sim::Pose2& p : poses) {
      laser.scan(p, ranges);
      for (std::size_t i = 0; i < ranges.size(); ++i) {
        const float r = ranges[i];
        if (!std::isfinite(r) || r < lc.range_min_m || r > lc.range_max_m) {
          std::ostringstream os;
          os << where(p) << ": laser ray " << i << " reads " << r << " (limits " << lc.range_min_m
             << " to " << lc.range_max_m << " m)";
          return os.str();
        }
      }
      camera.render(p, rgb);
      again.render(p, rgb2);
      if (rgb != rgb2) {
        return where(p) + ": two cameras of one seed render different frames";
      }
    }
  } catch (const std::exception& e) {
    return std::string("a sensor refused a loaded world: ") + e.what();
  }
  return "";
}

}  // namespace bcnav::test
