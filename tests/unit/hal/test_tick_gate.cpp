// The DDS board's lockstep gate for a controller that joins a waiting simulation late: the
// SimTick it sees first is the simulation's newest (transient local), the samples it lists
// were published before our readers matched and come only with the resends, each topic's
// reader matching on its own. The gate must release the tick once the resends brought them,
// and recognise a resend of a tick it already released (the board answers it again).
#include <gtest/gtest.h>

#include "hal/dds/tick_gate.hpp"

namespace bcnav::hal::dds {
namespace {

constexpr std::int64_t kPeriod = 50'000'000;
constexpr std::uint8_t kScan = 1u << kGateScan;
constexpr std::uint8_t kPose = 1u << kGatePose;
constexpr std::uint8_t kCamera = 1u << kGateCamera;
constexpr std::uint8_t kContact = 1u << kGateContact;

TickInfo tick(std::uint64_t n, std::uint8_t published) {
  return {.stamp_ns = static_cast<std::int64_t>(n) * kPeriod,
          .tick = n,
          .period_ns = kPeriod,
          .session = 9,
          .published = published};
}

TEST(TickGateLateJoin, ReleasesATickWhoseSamplesComeOnlyWithTheResends) {
  TickGate g;
  const std::uint8_t all = kScan | kPose | kCamera | kContact;
  const std::int64_t t7 = 7 * kPeriod;
  // The simulation waits at tick 7 (its controller went away); we match its clock first.
  EXPECT_FALSE(g.on_tick(tick(7, all)));
  // First resend: the scan and pose readers have matched, the camera reader not yet.
  EXPECT_FALSE(g.on_sample(kGateScan, t7));
  EXPECT_FALSE(g.on_sample(kGatePose, t7));
  EXPECT_FALSE(g.on_tick(tick(7, all))) << "released without the camera frame";
  // Second resend: the frame comes; the contacts of tick 7 never will (not resent).
  EXPECT_FALSE(g.on_sample(kGateScan, t7));
  EXPECT_FALSE(g.on_sample(kGatePose, t7));
  const auto r = g.on_sample(kGateCamera, t7);
  ASSERT_TRUE(r) << "a late reader's sample from a resend must complete the tick";
  EXPECT_EQ(r->tick, 7u);
  EXPECT_EQ(r->stamp_ns, t7);
  EXPECT_EQ(g.counters().incomplete, 1u);  // without its contacts
  // That resend's SimTick comes after the release, and every later one until our answer
  // arrives: recognised as the tick we hold, never released twice.
  EXPECT_FALSE(g.on_tick(tick(7, all)));
  EXPECT_FALSE(g.on_tick(tick(7, all)));
  EXPECT_EQ(g.reached_tick(), 7u);
  EXPECT_EQ(g.counters().repeated, 3u);
  EXPECT_EQ(g.counters().reached, 1u);
  // The answer got through: tick 8 is released as usual.
  EXPECT_FALSE(g.on_tick(tick(8, kScan | kPose)));
  EXPECT_FALSE(g.on_sample(kGatePose, 8 * kPeriod));
  ASSERT_TRUE(g.on_sample(kGateScan, 8 * kPeriod));
  EXPECT_EQ(g.reached_tick(), 8u);
}

TEST(TickGateLateJoin, SamplesBeforeTheFirstSimTickCount) {
  // The scan and pose readers matched first and got the resend's samples; the clock reader
  // matched after it and delivers the newest SimTick: released at once, nothing lost.
  TickGate g;
  EXPECT_FALSE(g.on_sample(kGateScan, 0));
  EXPECT_FALSE(g.on_sample(kGatePose, 0));
  const auto r = g.on_tick(tick(0, kScan | kPose));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->tick, 0u);
  EXPECT_EQ(g.counters().incomplete, 0u);
}

}  // namespace
}  // namespace bcnav::hal::dds
