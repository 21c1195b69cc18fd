// Execution-time statistics of the control loop: per stage and for the loop's start jitter.
// Everything is fixed-size and updated in O(1) without allocation, so it can run every tick on
// the control thread; only print_table() (at exit) goes through stdio.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <span>
#include <string_view>

#include "hal/types.hpp"

namespace bcnav::fw::control {

// Welford's online mean and variance: one pass, numerically stable (no sum of squares that
// cancels catastrophically when the mean is large against the spread, as with ns stamps).
class RunningStats {
 public:
  void add(double x) {
    ++count_;
    const double delta = x - mean_;
    mean_ += delta / static_cast<double>(count_);
    m2_ += delta * (x - mean_);
    if (count_ == 1 || x < min_) min_ = x;
    if (count_ == 1 || x > max_) max_ = x;
  }
  void reset() { *this = RunningStats{}; }

  std::uint64_t count() const { return count_; }
  double mean() const { return mean_; }
  // Population variance (divides by n): the spread of exactly the samples seen, which is what
  // a timing report describes. 0 for fewer than two samples.
  double variance() const { return count_ > 1 ? m2_ / static_cast<double>(count_) : 0.0; }
  // Sample variance (divides by n - 1), the unbiased estimate of the underlying distribution.
  double sample_variance() const {
    return count_ > 1 ? m2_ / static_cast<double>(count_ - 1) : 0.0;
  }
  double stddev() const;
  double min() const { return min_; }  // 0 when empty
  double max() const { return max_; }

 private:
  std::uint64_t count_ = 0;
  double mean_ = 0.0;
  double m2_ = 0.0;
  double min_ = 0.0;
  double max_ = 0.0;
};

// Latency histogram over microseconds, log-linear: bucket 0 is < 1 us, then every octave
// [2^k, 2^(k+1)) us for k = 0..19 is cut into kSubBuckets equal slices, and the last bucket
// holds >= 2^20 us (1.05 s). Why not plain log2: a factor-2 bucket cannot tell a p99 of 5.1 ms
// from 7.9 ms; 8 slices per octave bound the relative error of a quantile to 12.5% for 162
// counters (1.3 KiB), still tiny next to a scan. The exact min and max are kept as well, and
// quantiles are clamped to them, so p0 and p100 are exact.
class LatencyHistogram {
 public:
  static constexpr int kSubBuckets = 8;
  static constexpr int kOctaves = 20;  // 1 us .. 2^20 us
  static constexpr std::size_t kBuckets = 1 + kOctaves * kSubBuckets + 1;

  void add(std::int64_t ns);  // negative values count as 0
  void reset() { *this = LatencyHistogram{}; }

  std::uint64_t count() const { return count_; }
  std::uint64_t bucket_count(std::size_t i) const { return buckets_[i]; }
  // Estimated value (us) below which a fraction q in [0, 1] of the samples lie: linear within
  // the bucket that holds that rank, clamped to the exact min and max. 0 when empty.
  double quantile_us(double q) const;

  static std::size_t bucket_of(std::int64_t ns);
  static double lower_edge_us(std::size_t bucket);  // the overflow bucket's is 2^20 us
  static double upper_edge_us(std::size_t bucket);  // the overflow bucket's is +inf

 private:
  std::array<std::uint64_t, kBuckets> buckets_{};
  std::uint64_t count_ = 0;
  double min_us_ = 0.0;
  double max_us_ = 0.0;
};

// One timed quantity: execution time of a stage, or the loop's start jitter.
struct TimingSeries {
  RunningStats us;  // microseconds
  LatencyHistogram histogram;

  void add_ns(std::int64_t ns) {
    us.add(static_cast<double>(ns) * 1e-3);
    histogram.add(ns);
  }
  void reset() {
    us.reset();
    histogram.reset();
  }
};

// The loop's statistics: up to hal::kMaxStages named stages, the start jitter (actual start -
// deadline), and the scheduler's counters. RateLoop fills the loop-level part.
class StageStats {
 public:
  static constexpr std::size_t kMaxStages = hal::kMaxStages;
  static constexpr std::size_t kNameChars = 16;  // as hal::StageSummary::name, NUL included

  // At start-up: registers a stage (name truncated to 15 characters) and returns its index,
  // or -1 when all kMaxStages are taken.
  int add_stage(std::string_view name);
  std::size_t stage_count() const { return stage_count_; }
  const char* stage_name(std::size_t i) const { return names_[i].data(); }
  const TimingSeries& stage(std::size_t i) const { return stages_[i]; }

  void record_stage(std::size_t i, std::int64_t ns) {
    // Both bounds: the first lets the compiler see the array access is in range.
    if (i < kMaxStages && i < stage_count_) stages_[i].add_ns(ns);
  }
  void record_jitter(std::int64_t ns) { jitter_.add_ns(ns); }
  void count_tick() { ++ticks_; }
  void count_overrun(std::uint64_t skipped) {
    ++overruns_;
    skipped_cycles_ += skipped;
  }

  const TimingSeries& jitter() const { return jitter_; }
  std::uint64_t ticks() const { return ticks_; }
  std::uint64_t overruns() const { return overruns_; }
  std::uint64_t skipped_cycles() const { return skipped_cycles_; }

  // Clears the numbers, keeps the stage names (e.g. after warm-up).
  void reset();

 private:
  std::array<std::array<char, kNameChars>, kMaxStages> names_{};
  std::array<TimingSeries, kMaxStages> stages_{};
  std::size_t stage_count_ = 0;
  TimingSeries jitter_;
  std::uint64_t ticks_ = 0;
  std::uint64_t overruns_ = 0;
  std::uint64_t skipped_cycles_ = 0;
};

// The human-readable table (one row per stage and one for the jitter: count, mean, stddev,
// p50, p99, max in us; then ticks, overruns, skipped cycles) into `out`, NUL-terminated and
// truncated if it does not fit (~100 bytes a row; 2 KiB is plenty). Returns the length. Does
// not allocate: may run on the control thread.
std::size_t format_table(const StageStats& stats, std::span<char> out);

// The same table to a stream, for the summary at exit. Goes through stdio, which may allocate
// the stream's buffer on first use: call it at exit or from a non-real-time thread.
void print_table(const StageStats& stats, std::FILE* stream);

// The timing part of the 1 Hz status topic: ticks, overruns, skipped cycles, jitter mean/max
// and the stage summaries. Leaves the other fields alone. Does not allocate.
void fill_status(const StageStats& stats, hal::StatusData& status);

}  // namespace bcnav::fw::control
