// Closed loop against the in-process simulation: the laser policy explores every training
// world without touching a wall (the integration test of the whole stack relies on it), and the
// clearance policy on oracle b8 cells touches no more than the paper's CNN rule on the same.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tools/nav_eval/closed_loop.hpp"

namespace bcnav::tools::nav_eval {
namespace {

const std::vector<std::string> kTrainWorlds{"train_corridors", "train_l_shape", "train_open_square",
                                            "train_partitions", "train_pillars"};

TEST(ClosedLoop, LaserPolicyNeverTouchesAWallInTheTrainingWorlds) {
  for (const std::string& world : kTrainWorlds) {
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      RunConfig c;
      c.world = world;
      c.seconds = 60.0;
      c.policy_seed = seed;
      c.policy = PolicyKind::kLaser;
      const RunResult r = run_closed_loop(c);
      EXPECT_EQ(r.contacts, 0u) << world << " seed " << seed;
      EXPECT_GT(r.distance_m, 5.0) << world << " seed " << seed;  // it explores, not spins
    }
  }
}

TEST(ClosedLoop, ClearanceNoWorseThanThePaperRuleOnOracleB8) {
  std::uint32_t paper = 0;
  std::uint32_t clearance = 0;
  for (const std::string& world : kTrainWorlds) {
    for (std::uint64_t seed : {1u, 2u}) {
      RunConfig c;
      c.world = world;
      c.seconds = 60.0;
      c.policy_seed = seed;
      c.cells = fw::cells::CellKind::kB8;
      c.policy = PolicyKind::kCnnPaper;
      paper += run_closed_loop(c).contacts;
      c.policy = PolicyKind::kClearance;
      clearance += run_closed_loop(c).contacts;
    }
  }
  EXPECT_LE(clearance, paper);
  RecordProperty("paper_contacts", static_cast<int>(paper));
  RecordProperty("clearance_contacts", static_cast<int>(clearance));
}

TEST(ClosedLoop, ReproducibleForASeed) {
  RunConfig c;
  c.world = "train_pillars";
  c.seconds = 20.0;
  c.policy_seed = 5;
  const RunResult a = run_closed_loop(c);
  const RunResult b = run_closed_loop(c);
  EXPECT_EQ(a.contacts, b.contacts);
  EXPECT_EQ(a.distance_m, b.distance_m);
  EXPECT_EQ(a.turning_fraction, b.turning_fraction);
}

}  // namespace
}  // namespace bcnav::tools::nav_eval
