// The navigation policies and the safety layer on synthetic scans and activations.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "firmware_like/cells/front_cells.hpp"
#include "firmware_like/cells/scan_view.hpp"
#include "firmware_like/nav/blind_policy.hpp"
#include "firmware_like/nav/clearance_policy.hpp"
#include "firmware_like/nav/cnn_paper_policy.hpp"
#include "firmware_like/nav/laser_policy.hpp"
#include "firmware_like/nav/safety_layer.hpp"
#include "firmware_like/nav/turn_rng.hpp"

namespace bcnav::fw::nav {
namespace {

constexpr double kDt = 0.05;
constexpr float kPi = std::numbers::pi_v<float>;

struct Scan {
  std::vector<float> r = std::vector<float>(24, 10.0f);  // 15 deg apart, ray 0 ahead
  cells::ScanView view() const { return cells::ScanView{r, 0.0f, 2.0f * kPi / 24.0f, 10.0f}; }
};

TEST(TurnRng, ReproducibleAndBothSigns) {
  TurnRng a(42);
  TurnRng b(42);
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(a.next(), b.next());
  }
  TurnRng c(1);
  EXPECT_EQ(c.next(), 0x910A2DEC89025CC1ull);  // SplitMix64 reference output for seed 1
  int plus = 0;
  TurnRng d(7);
  for (int i = 0; i < 1000; ++i) {
    plus += d.sign() > 0 ? 1 : 0;
  }
  EXPECT_GT(plus, 400);
  EXPECT_LT(plus, 600);
}

TEST(LaserPolicy, ClearDrivesBlockedTurnsUntilClear) {
  LaserPolicy p;
  Scan s;
  Twist t = p.step(s.view(), kDt);
  EXPECT_DOUBLE_EQ(t.linear_mps, 1.0);
  EXPECT_DOUBLE_EQ(t.angular_rps, 0.0);
  EXPECT_FALSE(p.turning());
  s.r[0] = 1.9f;
  t = p.step(s.view(), kDt);
  EXPECT_DOUBLE_EQ(t.linear_mps, 0.0);
  EXPECT_DOUBLE_EQ(std::abs(t.angular_rps), 0.4);
  const double dir = t.angular_rps;
  // The direction is held for the whole blockage.
  for (int i = 0; i < 10; ++i) {
    EXPECT_DOUBLE_EQ(p.step(s.view(), kDt).angular_rps, dir);
  }
  s.r[0] = 2.0f;  // exactly 2 m: no longer "below 2 m"
  t = p.step(s.view(), kDt);
  EXPECT_DOUBLE_EQ(t.linear_mps, 1.0);
  EXPECT_FALSE(p.turning());
}

TEST(LaserPolicy, FrontConeIsConfigurable) {
  Scan s;
  s.r[2] = 1.0f;  // 30 deg to the left
  LaserPolicyConfig narrow;
  narrow.front_half_angle_rad = 15.0 * std::numbers::pi / 180.0;
  LaserPolicy a(narrow);
  EXPECT_FALSE(a.turning());
  EXPECT_DOUBLE_EQ(a.step(s.view(), kDt).linear_mps, 1.0);
  LaserPolicy b;  // default 30 deg includes ray 2
  EXPECT_DOUBLE_EQ(b.step(s.view(), kDt).linear_mps, 0.0);
  EXPECT_FLOAT_EQ(b.front_range_m(), 1.0f);
  // Empty or NaN scans are blocked.
  LaserPolicy c;
  const std::vector<float> none;
  EXPECT_DOUBLE_EQ(c.step(cells::ScanView{none, 0.0f, 0.1f, 10.0f}, kDt).linear_mps, 0.0);
  s.r[2] = std::nanf("");
  LaserPolicy e;
  EXPECT_DOUBLE_EQ(e.step(s.view(), kDt).linear_mps, 0.0);
}

TEST(LaserPolicy, DirectionReproducibleForASeedAndBothOccur) {
  Scan blocked;
  blocked.r[0] = 1.0f;
  int left = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    LaserPolicyConfig c;
    c.seed = seed;
    LaserPolicy a(c);
    LaserPolicy b(c);
    const double wa = a.step(blocked.view(), kDt).angular_rps;
    EXPECT_EQ(wa, b.step(blocked.view(), kDt).angular_rps);
    left += wa > 0.0 ? 1 : 0;
  }
  EXPECT_GT(left, 5);
  EXPECT_LT(left, 35);
}

TEST(LaserPolicy, CloseApproachesEndLegsAtDrawnRangesAndTurnUntilClear) {
  LaserPolicyConfig c;
  c.approach_min_m = 0.6;
  LaserPolicy p(c);
  LaserPolicy plain;  // approach off: every leg ends at 2 m
  EXPECT_DOUBLE_EQ(plain.leg_range_m(), 2.0);
  Scan s;
  double lowest = 2.0, highest = 0.0;
  for (int leg = 0; leg < 40; ++leg) {
    // Drive toward a wall 3 m ahead in 1 cm steps until the leg ends.
    const double end = p.leg_range_m();
    EXPECT_GE(end, 0.6);
    EXPECT_LE(end, 2.0);
    lowest = std::min(lowest, end);
    highest = std::max(highest, end);
    float r = 3.0f;
    for (; r > 0.0f; r -= 0.01f) {
      s.r[0] = r;
      if (p.step(s.view(), kDt).linear_mps == 0.0) break;
    }
    EXPECT_TRUE(p.turning());
    EXPECT_LT(static_cast<double>(r), end);
    EXPECT_GT(static_cast<double>(r), end - 0.011);
    // Turning goes on until the front is clear to 2 m, not just to the leg's range.
    s.r[0] = 1.99f;
    EXPECT_DOUBLE_EQ(p.step(s.view(), kDt).linear_mps, 0.0);
    s.r[0] = 2.0f;
    EXPECT_DOUBLE_EQ(p.step(s.view(), kDt).linear_mps, 1.0);
  }
  // The draws spread over the interval.
  EXPECT_LT(lowest, 0.9);
  EXPECT_GT(highest, 1.7);
}

TEST(LaserPolicy, CloseApproachesKeepThePlainRulesTurnDirections) {
  LaserPolicyConfig c;
  c.approach_min_m = 0.6;
  c.seed = 7;
  LaserPolicyConfig plain_config;
  plain_config.seed = 7;
  LaserPolicy a(c), plain(plain_config);
  Scan blocked, clear;
  blocked.r[0] = 0.3f;
  for (int i = 0; i < 20; ++i) {
    EXPECT_EQ(a.step(blocked.view(), kDt).angular_rps, plain.step(blocked.view(), kDt).angular_rps);
    EXPECT_EQ(a.step(clear.view(), kDt).linear_mps, plain.step(clear.view(), kDt).linear_mps);
  }
}

TEST(CnnPaperPolicy, FrontCellsAgainstTheMean) {
  EXPECT_TRUE(cells::is_front_cell(7, 8, std::numbers::pi / 4));
  EXPECT_TRUE(cells::is_front_cell(0, 8, std::numbers::pi / 4));
  EXPECT_TRUE(cells::is_front_cell(1, 8, std::numbers::pi / 4));
  EXPECT_FALSE(cells::is_front_cell(2, 8, std::numbers::pi / 4));
  EXPECT_FALSE(cells::is_front_cell(6, 8, std::numbers::pi / 4));
  CnnPaperPolicy p;
  // Wall ahead: front mean (1 + 0.5 + 0.5) / 3 = 0.667 > all mean 2 / 8 = 0.25.
  std::array<float, 8> ahead{1.0f, 0.5f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.5f};
  Twist t = p.step(ahead, kDt);
  EXPECT_TRUE(p.blocked());
  EXPECT_DOUBLE_EQ(t.linear_mps, 0.0);
  EXPECT_DOUBLE_EQ(std::abs(t.angular_rps), 0.4);
  // Corridor: sides saturated, front low: front 0.1 < mean (0.3 + 4) / 8.
  std::array<float, 8> corridor{0.1f, 0.1f, 1.0f, 1.0f, 0.1f, 1.0f, 1.0f, 0.1f};
  t = p.step(corridor, kDt);
  EXPECT_FALSE(p.blocked());
  EXPECT_DOUBLE_EQ(t.linear_mps, 1.0);
  // The paper rule's blind spot: everything saturated (a dead end) is not "blocked".
  std::array<float, 8> all{1, 1, 1, 1, 1, 1, 1, 1};
  p.step(all, kDt);
  EXPECT_FALSE(p.blocked());
  // Bad inputs: blocked.
  CnnPaperPolicy q;
  q.step(std::span<const float>{}, kDt);
  EXPECT_TRUE(q.blocked());
}

TEST(CnnPaperPolicy, DirectionReproducibleAndBothOccur) {
  std::array<float, 8> ahead{1.0f, 0.5f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.5f};
  int left = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    CnnPaperPolicyConfig c;
    c.seed = seed;
    CnnPaperPolicy a(c);
    CnnPaperPolicy b(c);
    const double wa = a.step(ahead, kDt).angular_rps;
    EXPECT_EQ(wa, b.step(ahead, kDt).angular_rps);
    left += wa > 0.0 ? 1 : 0;
  }
  EXPECT_GT(left, 5);
  EXPECT_LT(left, 35);
}

TEST(ClearancePolicy, BlocksOnDeadEndAndTurnsTowardTheOpenSide) {
  ClearancePolicy p;
  // Dead end with the right side open: cells 5, 6, 7 (right) low.
  std::array<float, 8> a{1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 0.1f, 0.1f, 0.3f};
  Twist t = p.step(a, kDt);
  EXPECT_TRUE(p.turning());
  EXPECT_DOUBLE_EQ(t.linear_mps, 0.0);
  EXPECT_DOUBLE_EQ(t.angular_rps, -0.4);  // clockwise = toward the right
  // Mirror: left open.
  ClearancePolicy q;
  std::array<float, 8> b{1.0f, 0.3f, 0.1f, 0.1f, 1.0f, 1.0f, 1.0f, 1.0f};
  EXPECT_DOUBLE_EQ(q.step(b, kDt).angular_rps, 0.4);
}

TEST(ClearancePolicy, HysteresisAndSlowRelease) {
  ClearancePolicy p;
  std::array<float, 8> a{};
  a.fill(0.04f);
  a[0] = 0.95f;  // blocked (>= 0.9)
  p.step(a, kDt);
  ASSERT_TRUE(p.turning());
  // 0.75 is below the block threshold but above the clear one: keeps turning.
  a[0] = 0.75f;
  for (int i = 0; i < 20; ++i) {
    p.step(a, kDt);
    EXPECT_TRUE(p.turning()) << i;
  }
  // A drop to 0.1 is released at 2 /s: from 0.75, 0.1 per tick, clear (< 0.6) on the 2nd tick.
  a[0] = 0.1f;
  p.step(a, kDt);
  EXPECT_TRUE(p.turning());
  const Twist t = p.step(a, kDt);
  EXPECT_FALSE(p.turning());
  EXPECT_GT(t.linear_mps, 0.0);
}

TEST(ClearancePolicy, SpeedAndCentring) {
  ClearancePolicy p;
  std::array<float, 8> open{};
  open.fill(0.04f);  // everything 10 m away
  Twist t = p.step(open, kDt);
  EXPECT_DOUBLE_EQ(t.linear_mps, 1.0);
  EXPECT_DOUBLE_EQ(t.angular_rps, 0.0);
  // Centre at 3 m (4/9): halfway between 2 and 4 m -> 0.35 + 0.5 * 0.65 = 0.675 m/s.
  ClearancePolicy q;
  std::array<float, 8> mid = open;
  mid[0] = 4.0f / 9.0f;
  EXPECT_NEAR(q.step(mid, kDt).linear_mps, 0.675, 1e-6);
  // Right diagonal (cell 7) saturated: slow, and steer left (positive).
  ClearancePolicy r;
  std::array<float, 8> right = open;
  right[7] = 1.0f;
  t = r.step(right, kDt);
  EXPECT_DOUBLE_EQ(t.linear_mps, 0.35);
  EXPECT_GT(t.angular_rps, 0.0);
}

TEST(ClearancePolicy, TieIsASeededCoinAndBothOccur) {
  std::array<float, 8> ahead{1.0f, 0.2f, 0.2f, 0.2f, 0.2f, 0.2f, 0.2f, 0.2f};
  int left = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    ClearancePolicyConfig c;
    c.seed = seed;
    ClearancePolicy a(c);
    ClearancePolicy b(c);
    const double wa = a.step(ahead, kDt).angular_rps;
    EXPECT_EQ(wa, b.step(ahead, kDt).angular_rps);
    left += wa > 0.0 ? 1 : 0;
  }
  EXPECT_GT(left, 5);
  EXPECT_LT(left, 35);
}

TEST(ClearancePolicy, FullTurnWithoutClearanceLowersTheThreshold) {
  ClearancePolicy p;
  std::array<float, 8> a{};
  a.fill(0.7f);
  a[0] = 1.0f;
  p.step(a, kDt);
  a[0] = 0.7f;  // never below 0.6
  int ticks = 0;
  while (p.turning() && ticks < 1000) {
    p.step(a, kDt);
    ++ticks;
  }
  // 2 pi / (0.4 rad/s * 0.05 s) = 314.2 ticks of turning, then 0.7 < 0.9 counts as clear.
  EXPECT_FALSE(p.turning());
  EXPECT_GE(ticks, 314);
  EXPECT_LE(ticks, 317);
}

TEST(SafetyLayer, TakeOverOnLaserBackOffTurnHandBack) {
  SafetyConfig c;  // touch at 0.33 m, back 1 s at 0.2 m/s, clear at 1 m within +-30 deg
  SafetyLayer s(c);
  hal::ContactData contact;
  Scan scan;
  EXPECT_FALSE(s.step(scan.view(), contact, kDt).has_value());
  EXPECT_FALSE(s.active());
  scan.r[0] = 0.30f;  // about to touch
  scan.r[6] = 0.5f;   // left is cluttered, right (ray 18) open
  auto t = s.step(scan.view(), contact, kDt);
  ASSERT_TRUE(t.has_value());
  EXPECT_TRUE(s.active());
  EXPECT_EQ(s.interventions(), 1u);
  EXPECT_DOUBLE_EQ(t->linear_mps, -0.2);
  // 1 s of backing: 20 ticks including the first.
  for (int i = 1; i < 20; ++i) {
    t = s.step(scan.view(), contact, kDt);
    ASSERT_TRUE(t.has_value());
    EXPECT_DOUBLE_EQ(t->linear_mps, -0.2) << i;
  }
  t = s.step(scan.view(), contact, kDt);
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(s.phase(), SafetyLayer::Phase::kTurning);
  EXPECT_DOUBLE_EQ(t->linear_mps, 0.0);
  EXPECT_DOUBLE_EQ(t->angular_rps, -0.4);  // toward the open right
  EXPECT_EQ(s.interventions(), 1u);
  scan.r[0] = 3.0f;  // front clear
  EXPECT_FALSE(s.step(scan.view(), contact, kDt).has_value());
  EXPECT_FALSE(s.active());
  EXPECT_EQ(s.interventions(), 1u);
}

TEST(SafetyLayer, ContactsCountOncePerTakeOver) {
  SafetyLayer s;
  Scan scan;
  hal::ContactData contact;
  contact.contacts_total = 3;  // the baseline at start is not a new contact
  EXPECT_FALSE(s.step(scan.view(), contact, kDt).has_value());
  contact.contacts_total = 4;
  ASSERT_TRUE(s.step(scan.view(), contact, kDt).has_value());
  EXPECT_EQ(s.interventions(), 1u);
  contact.contacts_total = 5;  // another contact during the take-over: same intervention
  ASSERT_TRUE(s.step(scan.view(), contact, kDt).has_value());
  EXPECT_EQ(s.interventions(), 1u);
  // Run it out: 1 s back, then the front (10 m) is clear at once.
  int ticks = 0;
  while (s.step(scan.view(), contact, kDt).has_value() && ticks < 100) {
    ++ticks;
  }
  EXPECT_FALSE(s.active());
  EXPECT_EQ(s.interventions(), 1u);
  // An ongoing touch triggers again.
  contact.touching = true;
  ASSERT_TRUE(s.step(scan.view(), contact, kDt).has_value());
  EXPECT_EQ(s.interventions(), 2u);
}

TEST(SafetyLayer, BackingStopsWhenSomethingIsBehind) {
  SafetyLayer s;
  Scan scan;
  hal::ContactData contact;
  scan.r[0] = 0.2f;
  ASSERT_DOUBLE_EQ(s.step(scan.view(), contact, kDt)->linear_mps, -0.2);
  scan.r[12] = 0.28f;  // directly behind, within radius + 0.05
  const auto t = s.step(scan.view(), contact, kDt);
  ASSERT_TRUE(t.has_value());
  EXPECT_DOUBLE_EQ(t->linear_mps, 0.0);
  EXPECT_EQ(s.phase(), SafetyLayer::Phase::kTurning);
}

}  // namespace
}  // namespace bcnav::fw::nav

namespace bcnav::fw::nav {
namespace {

// The blind baseline: legs of forward driving and of turning in place alternate, with lengths
// within the configured ranges, both turn directions, and the same sequence for the same seed.
TEST(BlindPolicy, AlternatesLegsWithinTheirRangesReproducibly) {
  const double dt = 0.05;
  BlindPolicy a(BlindPolicyConfig{.seed = 3}), b(BlindPolicyConfig{.seed = 3});
  BlindPolicy other(BlindPolicyConfig{.seed = 4});
  std::vector<double> forward_legs, turn_legs;
  bool turning = false, signs[2] = {false, false}, differs = false;
  double leg = 0.0;
  for (int i = 0; i < 20 * 600; ++i) {  // 10 minutes
    const Twist t = a.step(dt);
    const Twist u = b.step(dt);
    ASSERT_EQ(t.linear_mps, u.linear_mps);
    ASSERT_EQ(t.angular_rps, u.angular_rps);
    const Twist o = other.step(dt);
    differs = differs || o.angular_rps != t.angular_rps;
    const bool now_turning = t.angular_rps != 0.0;
    if (now_turning) {
      EXPECT_EQ(t.linear_mps, 0.0);
      EXPECT_DOUBLE_EQ(std::abs(t.angular_rps), 0.4);
      signs[t.angular_rps > 0] = true;
    } else {
      EXPECT_DOUBLE_EQ(t.linear_mps, 1.0);
    }
    if (now_turning != turning) {
      (turning ? turn_legs : forward_legs).push_back(leg);
      leg = 0.0;
      turning = now_turning;
    }
    leg += dt;
  }
  ASSERT_GT(turn_legs.size(), 10u);
  for (double l : forward_legs) {
    EXPECT_GE(l, 2.0 - 1e-9);
    EXPECT_LE(l, 8.0 + dt);
  }
  for (double l : turn_legs) {
    EXPECT_GE(l, 1.0 - 1e-9);
    EXPECT_LE(l, 5.0 + dt);
  }
  EXPECT_TRUE(signs[0] && signs[1]);
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace bcnav::fw::nav
