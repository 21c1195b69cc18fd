// bcnav-sim's fault injection alone (sim_backend/node/fault_injection.hpp): the settings it
// refuses, the fractions it drops and delays, that a seed always gives the same samples (lockstep
// stays deterministic) and that the delay settings leave the drop pattern alone, and the ring of
// held-back samples: order, release times, full, and no reallocation after construction.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim_backend/node/fault_injection.hpp"

namespace bcnav::sim {
namespace {

std::vector<FaultAction> draw(const FaultConfig& c, FaultStream stream, int n) {
  FaultDecider d(c, stream);
  std::vector<FaultAction> out;
  for (int i = 0; i < n; ++i) out.push_back(d.next());
  return out;
}

double share(const std::vector<FaultAction>& v, FaultAction a) {
  double n = 0;
  for (FaultAction x : v) n += x == a ? 1.0 : 0.0;
  return n / static_cast<double>(v.size());
}

TEST(FaultConfig, RefusesWhatCannotBeMeant) {
  EXPECT_EQ(check(FaultConfig{}), "");
  EXPECT_EQ(check(FaultConfig{.drop_fraction = 1.0}), "");
  EXPECT_EQ(check(FaultConfig{.delay_ms = 300, .delay_fraction = 0.5}), "");
  EXPECT_NE(check(FaultConfig{.drop_fraction = -0.1}), "");
  EXPECT_NE(check(FaultConfig{.drop_fraction = 1.5}), "");
  EXPECT_NE(check(FaultConfig{.drop_fraction = std::nan("")}), "");
  EXPECT_NE(check(FaultConfig{.delay_ms = -1, .delay_fraction = 0.5}), "");
  EXPECT_NE(check(FaultConfig{.delay_ms = 20'000, .delay_fraction = 0.5}), "");
  EXPECT_NE(check(FaultConfig{.delay_ms = 100, .delay_fraction = 2.0}), "");
  // A fraction to delay without a delay says what is missing.
  EXPECT_NE(check(FaultConfig{.delay_fraction = 0.5}).find("--fault-delay-ms"), std::string::npos);
}

TEST(FaultConfig, DescribesItself) {
  EXPECT_EQ(describe(FaultConfig{}), "none");
  EXPECT_EQ(describe(FaultConfig{.drop_fraction = 0.1, .seed = 3}),
            "drop 10% of scan and camera samples (seed 3)");
  EXPECT_EQ(describe(FaultConfig{.drop_fraction = 0.3, .delay_ms = 250, .delay_fraction = 0.05}),
            "drop 30% of scan and camera samples, delay 5% of the others by 250 ms (seed 1)");
}

TEST(FaultDecider, DropsAndDelaysTheFractionsAsked) {
  constexpr int kN = 100'000;
  for (const double drop : {0.0, 0.1, 0.3, 1.0}) {
    const auto v = draw(FaultConfig{.drop_fraction = drop, .delay_ms = 100, .delay_fraction = 0.2},
                        FaultStream::kScan, kN);
    // 4 standard deviations of a binomial share over 100,000 samples is at most 0.0063.
    EXPECT_NEAR(share(v, FaultAction::kDrop), drop, 0.0065) << drop;
    EXPECT_NEAR(share(v, FaultAction::kDelay), (1.0 - drop) * 0.2, 0.0065) << drop;
  }
  // Nothing asked, nothing done.
  const auto none = draw(FaultConfig{}, FaultStream::kCamera, kN);
  EXPECT_EQ(share(none, FaultAction::kPass), 1.0);
  // A delay fraction without a delay delays nothing.
  const auto no_delay = draw(FaultConfig{.delay_fraction = 0.5}, FaultStream::kCamera, kN);
  EXPECT_EQ(share(no_delay, FaultAction::kPass), 1.0);
}

TEST(FaultDecider, DropsAreNotBunchedMoreThanChanceSays) {
  // At 30 %, a sample follows a dropped one into the bin as often as any other (independent
  // draws): runs of drops are what the receiver's staleness limits must be judged against.
  const auto v = draw(FaultConfig{.drop_fraction = 0.3}, FaultStream::kScan, 100'000);
  double after_drop = 0, drops = 0;
  for (std::size_t i = 1; i < v.size(); ++i) {
    if (v[i - 1] != FaultAction::kDrop) continue;
    ++drops;
    after_drop += v[i] == FaultAction::kDrop ? 1.0 : 0.0;
  }
  EXPECT_NEAR(after_drop / drops, 0.3, 0.015);
}

TEST(FaultDecider, TheSeedDecidesAndTheDelaySettingsLeaveTheDropsAlone) {
  const FaultConfig c{.drop_fraction = 0.3, .seed = 7};
  EXPECT_EQ(draw(c, FaultStream::kScan, 1000), draw(c, FaultStream::kScan, 1000));
  FaultConfig other_seed = c;
  other_seed.seed = 8;
  EXPECT_NE(draw(c, FaultStream::kScan, 1000), draw(other_seed, FaultStream::kScan, 1000));
  // The streams draw apart: the camera does not lose exactly the scan's samples.
  EXPECT_NE(draw(c, FaultStream::kScan, 1000), draw(c, FaultStream::kCamera, 1000));

  FaultConfig with_delay = c;
  with_delay.delay_ms = 200;
  with_delay.delay_fraction = 0.5;
  const auto plain = draw(c, FaultStream::kScan, 1000);
  const auto delayed = draw(with_delay, FaultStream::kScan, 1000);
  int delays = 0;
  for (std::size_t i = 0; i < plain.size(); ++i) {
    EXPECT_EQ(plain[i] == FaultAction::kDrop, delayed[i] == FaultAction::kDrop) << i;
    delays += delayed[i] == FaultAction::kDelay ? 1 : 0;
  }
  EXPECT_GT(delays, 250);  // about 0.7 * 0.5 * 1000
}

TEST(DelayRing, ReleasesInOrderWhenDue) {
  DelayRing<float> ring(4, 3);
  EXPECT_TRUE(ring.empty());
  EXPECT_FALSE(ring.due(1'000'000'000));
  EXPECT_FALSE(ring.next_release_ns().has_value());
  const std::vector<float> a{1, 2, 3}, b{4, 5, 6};
  ASSERT_TRUE(ring.push(300, 0, a));
  ASSERT_TRUE(ring.push(350, 50, b));
  EXPECT_EQ(ring.next_release_ns(), 300);
  EXPECT_FALSE(ring.due(299));
  ASSERT_TRUE(ring.due(300));
  EXPECT_EQ(ring.front().stamp_ns, 0);
  EXPECT_EQ(ring.front().payload, a);
  ring.pop();
  EXPECT_FALSE(ring.due(349));
  ASSERT_TRUE(ring.due(350));
  EXPECT_EQ(ring.front().stamp_ns, 50);
  EXPECT_EQ(ring.front().payload, b);
  ring.pop();
  EXPECT_TRUE(ring.empty());
  ring.pop();  // harmless when empty
  EXPECT_TRUE(ring.empty());
}

TEST(DelayRing, SaysWhenFullAndWrapsWithoutReallocating) {
  DelayRing<std::uint8_t> ring(3, 8);
  std::vector<const std::uint8_t*> buffers;
  const std::vector<std::uint8_t> px(8, 9);
  for (int round = 0; round < 5; ++round) {
    for (int i = 0; i < 3; ++i) ASSERT_TRUE(ring.push(i, i, px)) << round << " " << i;
    EXPECT_TRUE(ring.full());
    EXPECT_FALSE(ring.push(99, 99, px));  // refused, nothing overwritten
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(ring.front().stamp_ns, i);
      if (round == 0) buffers.push_back(ring.front().payload.data());
      ring.pop();
    }
  }
  // The slots are the ones made at construction.
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(ring.push(i, i, px));
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(ring.front().payload.data(), buffers[static_cast<std::size_t>(i)]);
    ring.pop();
  }
  // A shorter payload fills the slot's start; a longer one is cut to the slot.
  const std::vector<std::uint8_t> longer(20, 1);
  ASSERT_TRUE(ring.push(0, 0, longer));
  EXPECT_EQ(ring.front().payload.size(), 8u);
}

TEST(DelayRing, CapacityHoldsEverySamplePendingAtOnce) {
  // 300 ms at 20 Hz: the samples of the last 300 ms are pending, 6 of them, and a margin.
  EXPECT_GE(DelayRing<float>::capacity_for(300, 20), 7u);
  EXPECT_LE(DelayRing<float>::capacity_for(300, 20), 10u);
  EXPECT_GE(DelayRing<float>::capacity_for(0, 20), 1u);
  EXPECT_GE(DelayRing<float>::capacity_for(10'000, 1000), 10'000u);
}

}  // namespace
}  // namespace bcnav::sim
