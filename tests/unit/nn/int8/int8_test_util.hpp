// Helpers of the int8 tests: aligned arenas, random networks and images, the float forward pass
// in the reference float kernels (plain loops), and calibration.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <new>
#include <random>
#include <span>
#include <vector>

#include "firmware_like/nn/arch.hpp"
#include "firmware_like/nn/int8/int8_network.hpp"
#include "firmware_like/nn/kernels/float_kernels.hpp"

namespace bcnav::fw::nn::test {

class AlignedBuffer {
 public:
  explicit AlignedBuffer(std::size_t n)
      : p_(static_cast<std::byte*>(::operator new (n, std::align_val_t{64}))), n_(n) {}
  ~AlignedBuffer() { ::operator delete (p_, std::align_val_t{64}); }
  AlignedBuffer(const AlignedBuffer&) = delete;
  AlignedBuffer& operator=(const AlignedBuffer&) = delete;
  std::span<std::byte> span() { return {p_, n_}; }

 private:
  std::byte* p_;
  std::size_t n_;
};

// Glorot-uniform weights, small random biases (so ReLUs are neither all on nor all off).
inline std::vector<float> random_params(const Arch& a, std::uint64_t seed) {
  const ParamLayout l = ParamLayout::of(a);
  std::vector<float> p(l.total, 0.f);
  std::mt19937_64 rng(seed);
  auto fill = [&](std::size_t at, std::size_t n, double fan_in, double fan_out) {
    const double lim = std::sqrt(6.0 / (fan_in + fan_out));
    std::uniform_real_distribution<float> u(float(-lim), float(lim));
    for (std::size_t i = 0; i < n; ++i) p[at + i] = u(rng);
  };
  auto bias = [&](std::size_t at, std::size_t n, float s) {
    std::uniform_real_distribution<float> u(-s, s);
    for (std::size_t i = 0; i < n; ++i) p[at + i] = u(rng);
  };
  fill(l.conv1_w, 9 * std::size_t(a.in_c) * a.conv1, 9.0 * a.in_c, 9.0 * a.conv1);
  bias(l.conv1_b, std::size_t(a.conv1), 0.1f);
  fill(l.conv2_w, 9 * std::size_t(a.conv1) * a.conv2, 9.0 * a.conv1, 9.0 * a.conv2);
  bias(l.conv2_b, std::size_t(a.conv2), 0.05f);
  fill(l.dense1_w, a.flat() * a.dense, double(a.flat()), a.dense);
  bias(l.dense1_b, std::size_t(a.dense), 0.05f);
  fill(l.dense2_w, std::size_t(a.dense) * a.out, a.dense, a.out);
  bias(l.dense2_b, std::size_t(a.out), 0.1f);
  return p;
}

// A smooth random image with some noise (closer to a camera frame than white noise).
inline std::vector<std::uint8_t> random_image(const Arch& a, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  const float fx = 0.05f + 0.3f * u(rng), fy = 0.05f + 0.3f * u(rng), ph = 6.f * u(rng);
  std::vector<std::uint8_t> img(a.input_size());
  for (int y = 0; y < a.in_h; ++y) {
    for (int x = 0; x < a.in_w; ++x) {
      for (int c = 0; c < a.in_c; ++c) {
        const float v = 128.f + 90.f * std::sin(fx * float(x) + fy * float(y) + ph + float(c)) +
                        30.f * (u(rng) - 0.5f);
        const float cl = v < 0.f ? 0.f : (v > 255.f ? 255.f : v);
        img[(std::size_t(y) * a.in_w + x) * a.in_c + c] = static_cast<std::uint8_t>(cl);
      }
    }
  }
  return img;
}

inline std::vector<std::uint8_t> noise_image(const Arch& a, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<std::uint8_t> img(a.input_size());
  for (auto& v : img) v = static_cast<std::uint8_t>(rng() & 0xff);
  return img;
}

// The float forward pass with the reference float kernels; widens `ranges` by this image.
inline std::vector<float> float_forward(const Arch& a, std::span<const float> p,
                                        std::span<const std::uint8_t> rgb,
                                        ActivationRanges* ranges = nullptr,
                                        std::vector<float>* logits = nullptr) {
  const FloatKernels& k = float_kernels_reference();
  const ParamLayout l = ParamLayout::of(a);
  std::vector<float> in(rgb.size());
  for (std::size_t i = 0; i < rgb.size(); ++i) in[i] = float(rgb[i]) / 255.f;
  const ConvGeom g1{a.in_h, a.in_w, a.in_c, a.conv1};
  std::vector<float> p1(a.p1_size());
  k.conv3x3_relu_pool(g1, in.data(), &p[l.conv1_w], &p[l.conv1_b], nullptr, p1.data(),
                      Range{0, g1.pooled_h()});
  const ConvGeom g2{a.p1_h(), a.p1_w(), a.conv1, a.conv2};
  std::vector<float> p2(a.flat());
  k.conv3x3_relu_pool(g2, p1.data(), &p[l.conv2_w], &p[l.conv2_b], nullptr, p2.data(),
                      Range{0, g2.pooled_h()});
  std::vector<float> h(std::size_t(a.dense));
  k.dense(static_cast<int>(a.flat()), p2.data(), &p[l.dense1_w], &p[l.dense1_b], h.data(),
          Range{0, a.dense});
  if (a.dense_relu) {
    for (auto& v : h) v = v > 0.f ? v : 0.f;
  }
  std::vector<float> z(std::size_t(a.out));
  k.dense(a.dense, h.data(), &p[l.dense2_w], &p[l.dense2_b], z.data(), Range{0, a.out});
  if (ranges != nullptr) {
    for (float v : p1) ranges->p1_max = v > ranges->p1_max ? v : ranges->p1_max;
    for (float v : p2) ranges->p2_max = v > ranges->p2_max ? v : ranges->p2_max;
    for (float v : h) {
      ranges->h_max = v > ranges->h_max ? v : ranges->h_max;
      ranges->h_min = v < ranges->h_min ? v : ranges->h_min;
    }
  }
  if (logits != nullptr) *logits = z;
  std::vector<float> out(z.size());
  for (std::size_t i = 0; i < z.size(); ++i) out[i] = 1.f / (1.f + std::exp(-z[i]));
  return out;
}

// Per-row max |w| of dense1, as the fused SGD kernel maintains it.
inline std::vector<float> dense1_absmax(const Arch& a, std::span<const float> p) {
  const ParamLayout l = ParamLayout::of(a);
  std::vector<float> m(std::size_t(a.dense), 0.f);
  for (int o = 0; o < a.dense; ++o) {
    for (std::size_t i = 0; i < a.flat(); ++i) {
      const float v = std::fabs(p[l.dense1_w + std::size_t(o) * a.flat() + i]);
      m[std::size_t(o)] = v > m[std::size_t(o)] ? v : m[std::size_t(o)];
    }
  }
  return m;
}

// The ISAs this machine runs (portable always).
inline std::vector<Isa> supported_isas() {
  std::vector<Isa> v{Isa::kPortable};
  if (avx2_supported()) v.push_back(Isa::kAvx2);
  if (avx512_supported()) v.push_back(Isa::kAvx512);
  return v;
}

}  // namespace bcnav::fw::nn::test
