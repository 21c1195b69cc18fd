// Small architectures for the network tests, instantiated here from network_impl.hpp so the
// tests run in milliseconds (also under the sanitizers).
#pragma once

#include <cstdint>
#include <vector>

#include "firmware_like/nn/network_impl.hpp"
#include "firmware_like/nn/rng.hpp"

namespace bcnav::fw::nn::test {

// 14x12 input -> conv 16 (12x10) -> pool 6x5 -> conv 16 (4x3) -> pool 2x1 -> 32 -> 8 -> 4.
inline constexpr Arch kTiny{12, 14, 3, 16, 16, 8, true, 0.0f, 4};
// The authors' shape of layers (wider conv2, dense without ReLU, dropout 0.5), small.
inline constexpr Arch kTinyAuthors{16, 18, 3, 16, 32, 12, false, 0.5f, 6};
// 34x34 input for the learning test: -> 32x32x16 -> 16x16 -> 14x14x16 -> 7x7 -> 784 -> 32 -> 8.
inline constexpr Arch kLearn{34, 34, 3, 16, 16, 32, true, 0.0f, 8};

inline std::vector<std::uint8_t> random_image(const Arch& a, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<std::uint8_t> img(a.input_size());
  for (auto& p : img) p = static_cast<std::uint8_t>(rng.next() >> 56);
  return img;
}

inline std::vector<float> random_target(const Arch& a, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<float> t(static_cast<std::size_t>(a.out));
  for (auto& v : t) v = rng.uniform01();
  return t;
}

}  // namespace bcnav::fw::nn::test
