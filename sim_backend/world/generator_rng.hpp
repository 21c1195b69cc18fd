// The world generator's random numbers: xoshiro256** seeded through splitmix64, integers only.
//
// The standard library's distributions are not specified bit for bit, so a seed would give
// other worlds with another standard library; these integer recipes give the same draws on
// every platform and compiler.
#pragma once

#include <cstdint>
#include <vector>

namespace bcnav::sim {

// One step of splitmix64: advances `state` and returns a well-mixed 64-bit value.
inline std::uint64_t splitmix64(std::uint64_t& state) {
  state += 0x9E3779B97F4A7C15ULL;
  std::uint64_t z = state;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// A seed derived from two values (a seed and an index): different pairs give unrelated seeds.
inline std::uint64_t mix_seeds(std::uint64_t a, std::uint64_t b) {
  std::uint64_t s = a;
  const std::uint64_t first = splitmix64(s);
  s = first ^ (b * 0xD1B54A32D192ED03ULL + 0x8CB92BA72F3D8DD7ULL);
  return splitmix64(s);
}

class GeneratorRng {
 public:
  explicit GeneratorRng(std::uint64_t seed) {
    std::uint64_t s = seed;
    for (std::uint64_t& word : state_) word = splitmix64(s);
  }

  std::uint64_t next() {
    const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }

  // A uniform integer in [lo, hi] (lo <= hi), by the multiply-shift method on 32 bits.
  int range(int lo, int hi) {
    if (hi <= lo) return lo;
    const std::uint64_t span = static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) - lo) + 1;
    const std::uint64_t r = ((next() >> 32) * span) >> 32;
    return static_cast<int>(static_cast<std::int64_t>(lo) + static_cast<std::int64_t>(r));
  }

  // True with a probability of `percent` in 100.
  bool chance(int percent) { return range(0, 99) < percent; }

  std::uint32_t u32() { return static_cast<std::uint32_t>(next() >> 32); }

  template <class T>
  const T& pick(const std::vector<T>& items) {
    return items[static_cast<std::size_t>(range(0, static_cast<int>(items.size()) - 1))];
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t state_[4] = {};
};

}  // namespace bcnav::sim
