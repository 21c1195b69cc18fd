#include "sim_backend/node/fault_injection.hpp"

#include <cmath>
#include <cstdio>

namespace bcnav::sim {

namespace {

bool is_fraction(double f) {
  return std::isfinite(f) && f >= 0.0 && f <= 1.0;
}

std::string percent(double f) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g%%", f * 100.0);
  return buf;
}

// splitmix64: small, fast, and the same sequence on every platform and standard library
// (std::uniform_real_distribution is not).
std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace

std::string check(const FaultConfig& c) {
  if (!is_fraction(c.drop_fraction)) {
    return "the drop fraction must be in [0, 1], got " + std::to_string(c.drop_fraction);
  }
  if (!is_fraction(c.delay_fraction)) {
    return "the delay fraction must be in [0, 1], got " + std::to_string(c.delay_fraction);
  }
  if (!std::isfinite(c.delay_ms) || c.delay_ms < 0.0 || c.delay_ms > FaultConfig::kMaxDelayMs) {
    return "the delay must be in [0, 10000] ms, got " + std::to_string(c.delay_ms);
  }
  if (c.delay_fraction > 0.0 && c.delay_ms <= 0.0) {
    return "a delay fraction needs a delay (--fault-delay-ms)";
  }
  return "";
}

std::string describe(const FaultConfig& c) {
  if (!c.active()) return "none";
  std::string s;
  if (c.drops()) s += "drop " + percent(c.drop_fraction) + " of scan and camera samples";
  if (c.delays()) {
    char ms[32];
    std::snprintf(ms, sizeof ms, "%.4g", c.delay_ms);
    s += s.empty() ? "delay " : ", delay ";
    s += percent(c.delay_fraction) +
         (c.drops() ? " of the others" : " of scan and camera samples") + " by " + ms + " ms";
  }
  return s + " (seed " + std::to_string(c.seed) + ")";
}

FaultDecider::FaultDecider(const FaultConfig& config, FaultStream stream)
    : drop_(config.drop_fraction),
      delay_(config.delays() ? config.delay_fraction : 0.0),
      state_((static_cast<std::uint64_t>(config.seed) << 8) ^ static_cast<std::uint64_t>(stream) ^
             0x6661756C74ULL) {  // "fault"
  splitmix64(state_);            // decorrelate neighbouring seeds
}

double FaultDecider::uniform() {
  return static_cast<double>(splitmix64(state_) >> 11) * 0x1.0p-53;
}

FaultAction FaultDecider::next() {
  // Two draws per sample, always: the drop pattern is the seed's whatever the delay settings.
  const double d = uniform();
  const double l = uniform();
  if (d < drop_) return FaultAction::kDrop;
  if (l < delay_) return FaultAction::kDelay;
  return FaultAction::kPass;
}

}  // namespace bcnav::sim
