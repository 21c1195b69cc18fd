#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <string_view>
#include <vector>

#include "firmware_like/control/stage_stats.hpp"

namespace bcnav::fw::control {
namespace {

struct TwoPass {
  double mean = 0.0;
  double variance = 0.0;  // population
};

TwoPass two_pass(const std::vector<double>& xs) {
  TwoPass r;
  for (const double x : xs) r.mean += x;
  r.mean /= static_cast<double>(xs.size());
  for (const double x : xs) r.variance += (x - r.mean) * (x - r.mean);
  r.variance /= static_cast<double>(xs.size());
  return r;
}

TEST(RunningStats, HandCheckedSequence) {
  // 2 4 4 4 5 5 7 9: mean 40/8 = 5; squared deviations 9+1+1+1+0+0+4+16 = 32, so the population
  // variance is 32/8 = 4 (stddev 2) and the sample variance 32/7.
  RunningStats s;
  for (const double x : {2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0}) s.add(x);
  EXPECT_EQ(s.count(), 8u);
  EXPECT_DOUBLE_EQ(s.mean(), 5.0);
  EXPECT_DOUBLE_EQ(s.variance(), 4.0);
  EXPECT_DOUBLE_EQ(s.stddev(), 2.0);
  EXPECT_DOUBLE_EQ(s.sample_variance(), 32.0 / 7.0);
  EXPECT_DOUBLE_EQ(s.min(), 2.0);
  EXPECT_DOUBLE_EQ(s.max(), 9.0);

  const TwoPass ref = two_pass({2, 4, 4, 4, 5, 5, 7, 9});
  EXPECT_DOUBLE_EQ(s.mean(), ref.mean);
  EXPECT_DOUBLE_EQ(s.variance(), ref.variance);
}

TEST(RunningStats, MatchesTwoPassWithLargeOffset) {
  // Nanosecond stamps: a large mean, a small spread. The naive sum of squares would lose it.
  std::vector<double> xs;
  RunningStats s;
  for (int i = 0; i < 1000; ++i) {
    const double x = 1e12 + static_cast<double>((i * 37) % 101) - 50.0;
    xs.push_back(x);
    s.add(x);
  }
  const TwoPass ref = two_pass(xs);
  EXPECT_NEAR(s.mean(), ref.mean, 1e-3);
  EXPECT_NEAR(s.variance(), ref.variance, ref.variance * 1e-6);
}

TEST(RunningStats, EmptySingleAndReset) {
  RunningStats s;
  EXPECT_EQ(s.count(), 0u);
  EXPECT_EQ(s.variance(), 0.0);
  s.add(-3.0);
  EXPECT_EQ(s.mean(), -3.0);
  EXPECT_EQ(s.variance(), 0.0);
  EXPECT_EQ(s.min(), -3.0);
  EXPECT_EQ(s.max(), -3.0);
  s.reset();
  EXPECT_EQ(s.count(), 0u);
  EXPECT_EQ(s.mean(), 0.0);
}

TEST(LatencyHistogram, BucketEdges) {
  using H = LatencyHistogram;
  EXPECT_EQ(H::kBuckets, 162u);
  EXPECT_EQ(H::bucket_of(-5), 0u);
  EXPECT_EQ(H::bucket_of(0), 0u);
  EXPECT_EQ(H::bucket_of(999), 0u);   // < 1 us
  EXPECT_EQ(H::bucket_of(1000), 1u);  // [1, 1.125) us
  EXPECT_EQ(H::bucket_of(1124), 1u);
  EXPECT_EQ(H::bucket_of(1125), 2u);  // [1.125, 1.25)
  EXPECT_EQ(H::bucket_of(1999), 8u);  // [1.875, 2)
  EXPECT_EQ(H::bucket_of(2000), 9u);  // [2, 2.25)
  EXPECT_EQ(H::bucket_of(2249), 9u);
  EXPECT_EQ(H::bucket_of(2250), 10u);
  EXPECT_EQ(H::bucket_of(10'000'000), 1u + 13 * 8 + 1);  // 10 ms: [8192, 9216) + 1 slice
  EXPECT_EQ(H::bucket_of(1'048'575'999), 160u);          // just under 2^20 us
  EXPECT_EQ(H::bucket_of(1'048'576'000), 161u);          // overflow: >= 1.05 s
  EXPECT_EQ(H::bucket_of(INT64_C(3'600'000'000'000)), 161u);

  EXPECT_EQ(H::lower_edge_us(0), 0.0);
  EXPECT_EQ(H::upper_edge_us(0), 1.0);
  EXPECT_EQ(H::lower_edge_us(2), 1.125);
  EXPECT_EQ(H::lower_edge_us(9), 2.0);
  EXPECT_EQ(H::upper_edge_us(160), 1048576.0);
  EXPECT_EQ(H::lower_edge_us(161), 1048576.0);
  EXPECT_TRUE(std::isinf(H::upper_edge_us(161)));
  // Every bucket's edges contain what bucket_of puts in it.
  for (std::size_t b = 1; b + 1 < H::kBuckets; ++b) {
    const auto lo_ns = static_cast<std::int64_t>(std::ceil(H::lower_edge_us(b) * 1000.0));
    const auto hi_ns = static_cast<std::int64_t>(std::ceil(H::upper_edge_us(b) * 1000.0)) - 1;
    EXPECT_EQ(H::bucket_of(lo_ns), b) << b;
    EXPECT_EQ(H::bucket_of(hi_ns), b) << b;
  }
}

TEST(LatencyHistogram, QuantilesOnScriptedSequence) {
  // 10 samples of 3 us (bucket [3, 3.25)) and 90 of 100 us (bucket [96, 104)).
  LatencyHistogram h;
  for (int i = 0; i < 10; ++i) h.add(3000);
  for (int i = 0; i < 90; ++i) h.add(100'000);
  EXPECT_EQ(h.count(), 100u);
  EXPECT_EQ(h.bucket_count(LatencyHistogram::bucket_of(3000)), 10u);
  EXPECT_EQ(h.bucket_count(LatencyHistogram::bucket_of(100'000)), 90u);
  // p5: rank 5 of the 10 in [3, 3.25): 3 + 0.25 * 5/10.
  EXPECT_DOUBLE_EQ(h.quantile_us(0.05), 3.125);
  // p50: rank 50 = 10 + 40 of the 90 in [96, 104): 96 + 8 * 40/90.
  EXPECT_DOUBLE_EQ(h.quantile_us(0.50), 96.0 + 8.0 * 40.0 / 90.0);
  // p99 would be 96 + 8 * 89/90 = 103.9 but is clamped to the exact max.
  EXPECT_DOUBLE_EQ(h.quantile_us(0.99), 100.0);
  EXPECT_DOUBLE_EQ(h.quantile_us(1.0), 100.0);
  EXPECT_DOUBLE_EQ(h.quantile_us(0.0), 3.0);
  EXPECT_DOUBLE_EQ(h.quantile_us(-1.0), 3.0);
}

TEST(LatencyHistogram, QuantileErrorBoundedByBucketWidth) {
  // 1..1000 us uniformly: the true p-quantile is ~1000 p; one slice is 1/8 of its octave.
  LatencyHistogram h;
  for (int us = 1; us <= 1000; ++us) h.add(us * 1000);
  for (const double q : {0.1, 0.25, 0.5, 0.9, 0.99}) {
    const double exact = 1000.0 * q;
    EXPECT_NEAR(h.quantile_us(q), exact, exact * 0.125) << q;
  }
  h.reset();
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.quantile_us(0.5), 0.0);
}

TEST(LatencyHistogram, OverflowBucketUsesExactMax) {
  LatencyHistogram h;
  h.add(2'000'000'000);  // 2 s
  h.add(3'000'000'000);
  EXPECT_EQ(h.bucket_count(LatencyHistogram::kBuckets - 1), 2u);
  EXPECT_LE(h.quantile_us(0.99), 3e6);
  EXPECT_GE(h.quantile_us(0.99), 2e6);
  EXPECT_DOUBLE_EQ(h.quantile_us(1.0), 3e6);
}

TEST(StageStats, NamesRecordsAndCounters) {
  StageStats s;
  EXPECT_EQ(s.add_stage("sense"), 0);
  EXPECT_EQ(s.add_stage("a_very_long_stage_name"), 1);
  EXPECT_STREQ(s.stage_name(1), "a_very_long_sta");  // 15 characters + NUL
  for (std::size_t i = 2; i < StageStats::kMaxStages; ++i) EXPECT_GE(s.add_stage("x"), 0);
  EXPECT_EQ(s.add_stage("one too many"), -1);

  s.record_stage(0, 1500);
  s.record_stage(0, 2500);
  s.record_stage(99, 1);  // out of range: ignored
  s.record_jitter(20'000);
  s.count_tick();
  s.count_tick();
  s.count_overrun(2);
  EXPECT_EQ(s.stage(0).us.count(), 2u);
  EXPECT_DOUBLE_EQ(s.stage(0).us.mean(), 2.0);
  EXPECT_EQ(s.ticks(), 2u);
  EXPECT_EQ(s.overruns(), 1u);
  EXPECT_EQ(s.skipped_cycles(), 2u);

  s.reset();
  EXPECT_EQ(s.ticks(), 0u);
  EXPECT_EQ(s.stage(0).us.count(), 0u);
  EXPECT_STREQ(s.stage_name(0), "sense");
}

TEST(StageStats, FormatTableAndStatus) {
  StageStats s;
  s.add_stage("sense");
  s.add_stage("forward");
  for (int i = 1; i <= 100; ++i) {
    s.record_stage(0, 1000 * i);
    s.record_stage(1, 250'000);
    s.record_jitter(40'000);
    s.count_tick();
  }
  s.count_overrun(3);

  std::array<char, 2048> buf{};
  const std::size_t n = format_table(s, buf);
  const std::string_view text(buf.data(), n);
  EXPECT_EQ(std::strlen(buf.data()), n);
  EXPECT_NE(text.find("stage"), std::string_view::npos);
  EXPECT_NE(text.find("p99_us"), std::string_view::npos);
  EXPECT_NE(text.find("sense"), std::string_view::npos);
  EXPECT_NE(text.find("forward"), std::string_view::npos);
  EXPECT_NE(text.find("250.0"), std::string_view::npos);
  EXPECT_NE(text.find("(start jitter)"), std::string_view::npos);
  EXPECT_NE(text.find("ticks 100, overruns 1, skipped cycles 3"), std::string_view::npos);

  // A small buffer truncates, NUL-terminated, without writing past it.
  std::array<char, 40> small{};
  small.fill('#');
  const std::size_t m = format_table(s, std::span<char>(small.data(), 32));
  EXPECT_EQ(m, 31u);
  EXPECT_EQ(small[31], '\0');
  EXPECT_EQ(small[32], '#');

  hal::StatusData status;
  status.stages[5].count = 77;  // stale entries are cleared
  fill_status(s, status);
  EXPECT_EQ(status.ticks, 100u);
  EXPECT_EQ(status.overruns, 1u);
  EXPECT_EQ(status.skipped_cycles, 3u);
  EXPECT_DOUBLE_EQ(status.jitter_mean_us, 40.0);
  EXPECT_DOUBLE_EQ(status.jitter_max_us, 40.0);
  EXPECT_EQ(status.stage_count, 2);
  EXPECT_STREQ(status.stages[0].name.data(), "sense");
  EXPECT_EQ(status.stages[0].count, 100u);
  EXPECT_DOUBLE_EQ(status.stages[0].mean_us, 50.5);
  EXPECT_DOUBLE_EQ(status.stages[0].max_us, 100.0);
  EXPECT_DOUBLE_EQ(status.stages[1].stddev_us, 0.0);
  EXPECT_EQ(status.stages[5].count, 0u);
}

}  // namespace
}  // namespace bcnav::fw::control
