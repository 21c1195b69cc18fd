// Gaussian noise for the sensors, drawn from a seeded std::mt19937.
//
// The standard library's std::normal_distribution is implementation-defined, so the same seed
// would give different noise with another standard library. These generators use only the
// mt19937 output, which the standard fixes bit for bit, so a seed means the same noise
// everywhere.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace bcnav::sim {

// Exact standard normal variates by the Box-Muller transform; the second value of each pair is
// kept for the next call.
class BoxMuller {
 public:
  double operator()(std::mt19937& rng) {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    // u1 in (0, 1] so that log(u1) is finite; u2 in [0, 1).
    const double u1 = (static_cast<double>(rng()) + 1.0) * kInv32;
    const double u2 = static_cast<double>(rng()) * kInv32;
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * std::numbers::pi * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

  void reset() { has_spare_ = false; }

 private:
  static constexpr double kInv32 = 1.0 / 4294967296.0;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

// Fast approximately normal variates for per-pixel image noise: 4096 equiprobable quantiles of
// the standard normal (|z| <= 3.4), rescaled to unit variance, picked by 12-bit slices of the
// mt19937 output (two values per draw). Cheap enough for 196,608 values per frame.
class NormalTable {
 public:
  static constexpr int kBits = 12;
  static constexpr std::size_t kSize = std::size_t{1} << kBits;

  NormalTable() {
    // Quantile z_i with Phi(z_i) = (i + 0.5) / kSize, by bisection on erfc.
    double sum2 = 0.0;
    for (std::size_t i = 0; i < kSize / 2; ++i) {
      const double p = (static_cast<double>(i) + 0.5) / static_cast<double>(kSize);  // < 0.5
      double lo = -10.0;
      double hi = 0.0;
      for (int it = 0; it < 64; ++it) {
        const double mid = 0.5 * (lo + hi);
        const double cdf = 0.5 * std::erfc(-mid / std::numbers::sqrt2);
        (cdf < p ? lo : hi) = mid;
      }
      const double z = 0.5 * (lo + hi);
      table_[i] = static_cast<float>(z);
      table_[kSize - 1 - i] = static_cast<float>(-z);
      sum2 += 2.0 * z * z;
    }
    const double scale = 1.0 / std::sqrt(sum2 / static_cast<double>(kSize));
    for (float& v : table_) v = static_cast<float>(v * scale);
  }

  float operator[](std::uint32_t index) const { return table_[index & (kSize - 1)]; }

 private:
  std::array<float, kSize> table_{};
};

}  // namespace bcnav::sim
