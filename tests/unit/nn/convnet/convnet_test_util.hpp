// Shared pieces of the ConvNet tests: random tensors, the kernel tables to test, a tiny shape
// and a synthetic task with a known answer.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "nn/convnet/conv_kernels.hpp"
#include "nn/convnet/convnet.hpp"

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

}  // namespace bcnav::fw::nn::test
