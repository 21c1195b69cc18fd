// The drive-command comparison on its own: matching by tick whichever side comes first, bit
// exactness, the first divergence, and what is left unmatched.
#include <gtest/gtest.h>

#include <cmath>

#include "hal/replay/drive_compare.hpp"

namespace bcnav::hal::replay {
namespace {

TEST(DriveComparator, MatchesByTickWhicheverSideArrivesFirst) {
  DriveComparator c;
  c.tick_replayed(0);
  c.tick_replayed(1);
  c.replayed(0, {0.1, 0.2, 0});
  c.recorded(1, {0.3, 0.4, 0});
  c.recorded(0, {0.1, 0.2, 0});
  c.replayed(1, {0.3, 0.4, 0});
  const ReplayReport r = c.finish();
  EXPECT_EQ(r.ticks, 2u);
  EXPECT_EQ(r.compared, 2u);
  EXPECT_EQ(r.divergences, 0u);
  EXPECT_FALSE(r.first);
}

TEST(DriveComparator, BitExactNotApproximate) {
  DriveComparator c;
  c.tick_replayed(3);
  c.recorded(3, {0.0, 0.5, 0});
  c.replayed(3, {-0.0, 0.5, 0});  // equal as numbers, different bits
  const ReplayReport r = c.finish();
  ASSERT_TRUE(r.first);
  EXPECT_EQ(r.first->field, "linear_mps");
  EXPECT_EQ(r.line(),
            "replay: first divergence at tick 3: linear_mps recorded 0 replayed -0 (1 ticks, 1 "
            "commands compared, 1 divergences)");
}

TEST(DriveComparator, KeepsTheEarliestDivergenceAndComparesFlags) {
  DriveComparator c;
  for (std::uint64_t t = 0; t < 6; ++t) c.tick_replayed(t);
  c.replayed(5, {1.0, 1.0, 0});
  c.replayed(2, {1.0, 1.0, 0});
  c.recorded(5, {1.0, 2.0, 0});  // compared first, but tick 2 is earlier
  c.recorded(2, {1.0, 1.0, 1});
  const ReplayReport r = c.finish();
  EXPECT_EQ(r.divergences, 2u);
  ASSERT_TRUE(r.first);
  EXPECT_EQ(r.first->tick, 2u);
  EXPECT_EQ(r.first->field, "flags");
  EXPECT_EQ(r.first->recorded, 1.0);
  EXPECT_EQ(r.first->replayed, 0.0);
  EXPECT_EQ(r.unanswered, 4u);  // ticks 0, 1, 3, 4
}

TEST(DriveComparator, SecondAnswersAreExtraAndUnmatchedAreCounted) {
  DriveComparator c;
  c.tick_replayed(0);
  c.tick_replayed(1);
  c.recorded(0, {1.0, 0.0, 0});
  c.recorded(0, {9.0, 0.0, 0});  // a second recorded answer: the first one counts
  c.replayed(0, {1.0, 0.0, 0});
  c.replayed(0, {5.0, 0.0, 0});
  c.replayed(1, {1.0, 0.0, 0});  // the recording has none for tick 1
  const ReplayReport r = c.finish();
  EXPECT_EQ(r.compared, 1u);
  EXPECT_EQ(r.divergences, 0u);
  EXPECT_EQ(r.extra_answers, 2u);
  EXPECT_EQ(r.without_recorded, 1u);
  EXPECT_NE(r.json().find("\"without_recorded\": 1"), std::string::npos) << r.json();
}

TEST(DriveComparator, NanIsComparedByBits) {
  DriveComparator c;
  c.tick_replayed(0);
  c.recorded(0, {std::nan(""), 0.0, 0});
  c.replayed(0, {std::nan(""), 0.0, 0});
  EXPECT_EQ(c.finish().divergences, 0u);
}

}  // namespace
}  // namespace bcnav::hal::replay
