#include "firmware_like/control/stage_stats.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "firmware_like/control/fixed_text.hpp"

namespace bcnav::fw::control {

double RunningStats::stddev() const {
  return std::sqrt(variance());
}

std::size_t LatencyHistogram::bucket_of(std::int64_t ns) {
  if (ns < 1000) return 0;
  const double us = static_cast<double>(ns) * 1e-3;
  // us = m * 2^e with m in [0.5, 1): the octave is e - 1, the position in it 2m - 1 in [0, 1).
  // frexp is exact, so the edges (multiples of 2^k / 8 us) fall into the right bucket.
  int e = 0;
  const double m = std::frexp(us, &e);
  const int octave = e - 1;
  if (octave >= kOctaves) return kBuckets - 1;
  const int sub = std::min(kSubBuckets - 1, static_cast<int>((2.0 * m - 1.0) * kSubBuckets));
  return static_cast<std::size_t>(1 + octave * kSubBuckets + sub);
}

double LatencyHistogram::lower_edge_us(std::size_t bucket) {
  if (bucket == 0) return 0.0;
  if (bucket >= kBuckets - 1) return std::ldexp(1.0, kOctaves);
  const int i = static_cast<int>(bucket) - 1;
  const int octave = i / kSubBuckets;
  const int sub = i % kSubBuckets;
  return std::ldexp(1.0 + static_cast<double>(sub) / kSubBuckets, octave);
}

double LatencyHistogram::upper_edge_us(std::size_t bucket) {
  if (bucket >= kBuckets - 1) return std::numeric_limits<double>::infinity();
  return lower_edge_us(bucket + 1);
}

void LatencyHistogram::add(std::int64_t ns) {
  if (ns < 0) ns = 0;
  const double us = static_cast<double>(ns) * 1e-3;
  ++buckets_[bucket_of(ns)];
  ++count_;
  if (count_ == 1 || us < min_us_) min_us_ = us;
  if (count_ == 1 || us > max_us_) max_us_ = us;
}

double LatencyHistogram::quantile_us(double q) const {
  if (count_ == 0) return 0.0;
  q = std::clamp(q, 0.0, 1.0);
  const double rank = q * static_cast<double>(count_);
  double below = 0.0;
  for (std::size_t b = 0; b < kBuckets; ++b) {
    const auto n = static_cast<double>(buckets_[b]);
    if (n == 0.0) continue;
    if (below + n >= rank) {
      // The overflow bucket has no upper edge: its best estimate is the exact max.
      const double lo = lower_edge_us(b);
      const double hi = b == kBuckets - 1 ? max_us_ : upper_edge_us(b);
      const double v = lo + (hi - lo) * ((rank - below) / n);
      return std::clamp(v, min_us_, max_us_);
    }
    below += n;
  }
  return max_us_;
}

int StageStats::add_stage(std::string_view name) {
  if (stage_count_ >= kMaxStages) return -1;
  FixedText(names_[stage_count_]).str(name);  // truncated to fit, NUL-terminated
  stages_[stage_count_].reset();
  return static_cast<int>(stage_count_++);
}

void StageStats::reset() {
  for (auto& s : stages_) s.reset();
  jitter_.reset();
  ticks_ = 0;
  overruns_ = 0;
  skipped_cycles_ = 0;
}

namespace {

constexpr std::size_t kNameCol = 16;
constexpr std::size_t kNumCol = 11;

void row(FixedText& t, std::string_view name, const TimingSeries& s) {
  t.str_left(name, kNameCol)
      .num_right(s.us.count(), kNumCol)
      .fixed_right(s.us.mean(), 1, kNumCol)
      .fixed_right(s.us.stddev(), 1, kNumCol)
      .fixed_right(s.histogram.quantile_us(0.50), 1, kNumCol)
      .fixed_right(s.histogram.quantile_us(0.99), 1, kNumCol)
      .fixed_right(s.us.max(), 1, kNumCol)
      .ch('\n');
}

}  // namespace

std::size_t format_table(const StageStats& stats, std::span<char> out) {
  FixedText t(out);
  t.str_left("stage", kNameCol);
  for (const std::string_view h : {"count", "mean_us", "stddev_us", "p50_us", "p99_us", "max_us"}) {
    t.ch(' ', kNumCol - h.size()).str(h);
  }
  t.ch('\n');
  for (std::size_t i = 0; i < stats.stage_count(); ++i) {
    row(t, stats.stage_name(i), stats.stage(i));
  }
  row(t, "(start jitter)", stats.jitter());
  t.str("ticks ")
      .num(stats.ticks())
      .str(", overruns ")
      .num(stats.overruns())
      .str(", skipped cycles ")
      .num(stats.skipped_cycles())
      .ch('\n');
  return t.size();
}

void print_table(const StageStats& stats, std::FILE* stream) {
  // (2 + kMaxStages) rows of ~82 characters and the counter line.
  std::array<char, 2048> buffer{};
  format_table(stats, buffer);
  std::fputs(buffer.data(), stream);
}

void fill_status(const StageStats& stats, hal::StatusData& status) {
  status.ticks = stats.ticks();
  status.overruns = stats.overruns();
  status.skipped_cycles = stats.skipped_cycles();
  status.jitter_mean_us = stats.jitter().us.mean();
  status.jitter_max_us = stats.jitter().us.max();
  const std::size_t n = std::min(stats.stage_count(), status.stages.size());
  status.stage_count = static_cast<std::uint8_t>(n);
  for (std::size_t i = 0; i < status.stages.size(); ++i) {
    hal::StageSummary& s = status.stages[i];
    s = hal::StageSummary{};
    if (i >= n) continue;
    static_assert(sizeof(s.name) == StageStats::kNameChars);
    std::copy_n(stats.stage_name(i), StageStats::kNameChars, s.name.data());
    s.count = stats.stage(i).us.count();
    s.mean_us = stats.stage(i).us.mean();
    s.stddev_us = stats.stage(i).us.stddev();
    s.max_us = stats.stage(i).us.max();
  }
}

}  // namespace bcnav::fw::control
