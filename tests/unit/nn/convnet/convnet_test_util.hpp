// Shared pieces of the ConvNet tests: random tensors, the kernel tables to test, a tiny shape,
// a synthetic task with a known answer, and the gradient check against finite differences.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include "firmware_like/nn/convnet/conv_kernels.hpp"
#include "firmware_like/nn/convnet/convnet.hpp"

namespace bcnav::fw::nn::test {

// n values uniform in [-1, 1) from a seed.
inline std::vector<float> random_vec(std::size_t n, std::uint32_t seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<float> d(-1.0f, 1.0f);
  std::vector<float> v(n);
  for (auto& x : v) x = d(gen);
  return v;
}

// The fast kernel tables this machine runs (portable always).
inline std::vector<const ConvKernels*> fast() {
  std::vector<const ConvKernels*> k{&conv_kernels_portable()};
  if (avx2_supported()) k.push_back(&conv_kernels_avx2());
  return k;
}

inline ConvNetArch tiny_arch() {
  ConvNetArch a;
  a.in = 16;
  a.layers = 2;
  a.channels = {16, 16, 0, 0, 0, 0};
  a.head = 8;
  a.out = 3;
  return a;
}

// A textured image with a dark vertical bar; the three targets say whether the bar is in the
// left, middle or right third (1) or not (0).
struct Sample {
  std::vector<std::uint8_t> rgb;
  std::vector<float> target;
};

inline Sample bar_sample(int in, std::mt19937& gen) {
  Sample s;
  s.rgb.resize(std::size_t(in) * in * 3);
  std::uniform_int_distribution<int> tex(90, 230), col(0, in - 3);
  const int bar = col(gen);
  for (int y = 0; y < in; ++y) {
    for (int x = 0; x < in; ++x) {
      const bool dark = x >= bar && x < bar + 3;
      for (int c = 0; c < 3; ++c) {
        s.rgb[(std::size_t(y) * in + x) * 3 + c] = static_cast<std::uint8_t>(dark ? 20 : tex(gen));
      }
    }
  }
  const int third = (bar + 1) * 3 / in;
  s.target = {third == 0 ? 1.0f : 0.0f, third == 1 ? 1.0f : 0.0f, third >= 2 ? 1.0f : 0.0f};
  return s;
}

// n samples back to back, as train_batch takes them.
inline void batch_of(int in, int n, std::mt19937& gen, std::vector<std::uint8_t>& rgb,
                     std::vector<float>& target) {
  rgb.clear();
  target.clear();
  for (int i = 0; i < n; ++i) {
    const Sample s = bar_sample(in, gen);
    rgb.insert(rgb.end(), s.rgb.begin(), s.rgb.end());
    target.insert(target.end(), s.target.begin(), s.target.end());
  }
}

// Plain SGD, learning rate 1, no momentum: one train_batch subtracts exactly the gradient.
inline ConvNetOptions sgd_unit_step(Isa isa, int batch) {
  ConvNetOptions o;
  o.isa = isa;
  o.batch = batch;
  o.optimizer.kind = OptimizerKind::kSgdNesterov;
  o.optimizer.learning_rate = 1.0f;
  o.optimizer.momentum = 0.0f;
  return o;
}

// The gradient of train_batch's loss (the batch's mean MSE, with the batch's own normalization
// statistics) that one update of `net` (made with sgd_unit_step) applies, against central
// finite differences of that loss at each probed parameter. Returns how many probes had a
// finite difference above 1e-4 (a check of all-zero gradients would mean nothing).
inline int expect_gradient_matches_finite_differences(ConvNet& net,
                                                      const std::vector<std::uint8_t>& rgb,
                                                      const std::vector<float>& target, int n,
                                                      const std::vector<std::size_t>& probe,
                                                      const char* isa) {
  const std::vector<float> p0(net.params().begin(), net.params().end());
  net.train_batch(rgb, target, n);
  std::vector<float> grad(p0.size());
  for (std::size_t i = 0; i < p0.size(); ++i) grad[i] = p0[i] - net.params()[i];
  auto loss_at = [&](const std::vector<float>& p) {
    std::copy(p.begin(), p.end(), net.params().begin());
    return double(net.train_batch(rgb, target, n));
  };
  // Small enough that no probe crosses a ReLU kink, large enough for the float loss.
  const float eps = 5e-4f;
  int significant = 0;
  for (const std::size_t i : probe) {
    std::vector<float> p = p0;
    p[i] = p0[i] + eps;
    const double up = loss_at(p);
    p[i] = p0[i] - eps;
    const double down = loss_at(p);
    const double fd = (up - down) / (2.0 * eps);
    const double scale = std::max({std::abs(fd), std::abs(double(grad[i])), 1e-3});
    EXPECT_NEAR(grad[i], fd, 0.05 * scale + 2e-5) << "parameter " << i << " isa " << isa;
    if (std::abs(fd) > 1e-4) ++significant;
  }
  return significant;
}

}  // namespace bcnav::fw::nn::test
