// A small, fully specified random generator (xoshiro256** seeded through splitmix64), so
// initial weights and dropout masks are the same for a seed on every platform and library.
#pragma once

#include <array>
#include <cstdint>

namespace bcnav::fw::nn {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) { reseed(seed); }

  void reseed(std::uint64_t seed) {
    for (auto& word : s_) {
      seed += 0x9E3779B97F4A7C15ull;
      std::uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      word = z ^ (z >> 31);
    }
  }

  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // Uniform in [0, 1) with 24 random bits: exact in float.
  float uniform01() { return static_cast<float>(next() >> 40) * (1.0f / 16777216.0f); }
  // Uniform in [-limit, limit).
  float uniform(float limit) { return (2.0f * uniform01() - 1.0f) * limit; }

  // The four state words, so a generator can be saved and resumed exactly (replay buffer).
  std::array<std::uint64_t, 4> state() const { return {s_[0], s_[1], s_[2], s_[3]}; }
  // An all-zero state would stay zero forever; callers restore states they saved.
  void set_state(const std::array<std::uint64_t, 4>& words) {
    for (int i = 0; i < 4; ++i) s_[i] = words[static_cast<std::size_t>(i)];
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4]{};
};

}  // namespace bcnav::fw::nn
