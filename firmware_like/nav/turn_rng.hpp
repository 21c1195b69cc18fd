// The policies' own random source (SplitMix64). Standard distributions are not used because
// their output may differ between library versions, and a run must be bit-reproducible for a
// seed on any build.
#pragma once

#include <cstdint>

namespace bcnav::fw::nav {

class TurnRng {
 public:
  explicit TurnRng(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // +1 (counter-clockwise) or -1, each with probability 1/2 (the top bit: the best mixed).
  int sign() { return (next() >> 63) != 0 ? 1 : -1; }

 private:
  std::uint64_t state_;
};

}  // namespace bcnav::fw::nav
