// The int8 copy of the paper's network on real camera frames of a built-in world: the network
// is trained briefly on laser-free synthetic targets (the mean brightness of 8 vertical bands of
// the frame), calibrated on frames by its float forward passes, requantized, and its int8
// outputs compared with the float ones on held-out frames. Prints the max and mean |difference|.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "firmware_like/nn/network.hpp"
#include "sim_backend/sensors/camera.hpp"
#include "sim_backend/world/outline.hpp"
#include "sim_backend/world/world_loader.hpp"

namespace bcnav::fw::nn {
namespace {

constexpr Arch kA = paper_arch(8);

std::vector<float> band_brightness(const std::vector<std::uint8_t>& rgb) {
  std::vector<float> t(kA.out, 0.f);
  const int band = kA.in_w / kA.out;
  for (int y = 0; y < kA.in_h; ++y) {
    for (int x = 0; x < band * kA.out; ++x) {
      const std::size_t k = (std::size_t(y) * kA.in_w + x) * 3;
      t[std::size_t(x / band)] += float(rgb[k] + rgb[k + 1] + rgb[k + 2]);
    }
  }
  for (auto& v : t) v /= float(band) * float(kA.in_h) * 3.f * 255.f;
  return t;
}

TEST(Int8Camera, PaperNetworkOnRenderedFrames) {
  const sim::World world = sim::load_world(sim::kDefaultWorld);
  const sim::Outline outline = sim::make_outline(world);
  sim::CameraConfig cfg;
  cfg.width = kA.in_w;
  cfg.height = kA.in_h;
  cfg.noise_std = 2.0;
  sim::Camera cam(world, outline, cfg);
  // Frames from every spawn, turning on the spot.
  std::vector<std::vector<std::uint8_t>> frames;
  for (int i = 0; frames.size() < 24; ++i) {
    sim::Pose2 p = world.spawns[std::size_t(i) % world.spawns.size()];
    p.yaw += 0.7 * i;
    frames.emplace_back(cam.bytes());
    cam.render(p, frames.back());
  }
  const std::size_t n_train = 16;

  NetworkOptions opt;
  opt.threads = 1;
  opt.seed = 3;
  Network<kA> net(opt);
  std::vector<float> out(kA.out), out8(kA.out);
  for (int epoch = 0; epoch < 2; ++epoch) {
    for (std::size_t i = 0; i < n_train; ++i) net.train(frames[i], band_brightness(frames[i]));
  }
  // Calibration: the float forward passes record the activation ranges.
  for (std::size_t i = 0; i < n_train; ++i) net.forward(frames[i], out);
  net.refresh_int8();

  double max_diff = 0.0, sum_diff = 0.0, max_err_f = 0.0;
  int count = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    net.forward_int8(frames[i], out8);
    net.forward(frames[i], out);
    const auto t = band_brightness(frames[i]);
    for (int o = 0; o < kA.out; ++o) {
      const double d = std::fabs(double(out8[o]) - double(out[o]));
      max_diff = std::max(max_diff, d);
      sum_diff += d;
      max_err_f = std::max(max_err_f, std::fabs(double(out[o]) - double(t[std::size_t(o)])));
      ++count;
    }
  }
  std::printf(
      "  int8 (%s) vs float on %zu camera frames (%zu held out): |diff| max %.5f mean %.5f"
      " (float vs target: max %.3f)\n",
      net.int8().kernels_name(), frames.size(), frames.size() - n_train, max_diff, sum_diff / count,
      max_err_f);
  EXPECT_LT(max_diff, 0.03);
  EXPECT_LT(sum_diff / count, 0.01);
}

}  // namespace
}  // namespace bcnav::fw::nn
