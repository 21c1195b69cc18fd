// Timing of a callable for the benchmarks: median, min and max in milliseconds over repeated
// calls, after untimed warm-up calls. Shared by bcnav-bench and the peer programs.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <utility>
#include <vector>

#include "tools/bench/nn/results.hpp"

namespace bcnav::tools::bench {

struct Stats {
  double median = 0, min = 0, max = 0;
};

inline Stats stats_of(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  s.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  s.min = v.front();
  s.max = v.back();
  return s;
}

// Median/min/max in milliseconds of `reps` calls of f after `warmup` untimed ones.
template <class F>
Stats time_ms(int warmup, int reps, F&& f) {
  for (int i = 0; i < warmup; ++i) f();
  std::vector<double> t;
  t.reserve(static_cast<std::size_t>(reps));
  for (int i = 0; i < reps; ++i) {
    const auto a = std::chrono::steady_clock::now();
    f();
    const auto b = std::chrono::steady_clock::now();
    t.push_back(std::chrono::duration<double, std::milli>(b - a).count());
  }
  return stats_of(std::move(t));
}

// time_ms as the report's Timing (measured when any call was timed).
template <class F>
Timing timed(int warmup, int reps, F&& f) {
  const Stats s = time_ms(warmup, reps, std::forward<F>(f));
  Timing r;
  r.measured = reps > 0;
  r.reps = reps;
  r.median_ms = s.median;
  r.min_ms = s.min;
  r.max_ms = s.max;
  return r;
}

}  // namespace bcnav::tools::bench
