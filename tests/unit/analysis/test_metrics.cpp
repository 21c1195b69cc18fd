// Per-episode metrics on synthetic tracks whose answers are known by hand, and the driving
// policies' blocked-ahead test as the analysis applies it to recorded activations.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <span>
#include <vector>

#include "firmware_like/nav/clearance_policy.hpp"
#include "firmware_like/nav/cnn_paper_policy.hpp"
#include "sim_backend/world/world_loader.hpp"
#include "tests/support/synthetic_run.hpp"
#include "tools/analysis/allocentric.hpp"
#include "tools/analysis/blocked_ahead.hpp"
#include "tools/analysis/metrics.hpp"

namespace bcnav::tools::analysis {
namespace {

constexpr double kPi = std::numbers::pi;

PoseSample at(double t, double x, double y, double v = 1.0) {
  PoseSample p;
  p.t_s = t;
  p.x_m = x;
  p.y_m = y;
  p.forward_mps = v;
  return p;
}

TEST(Metrics, DistanceOfASquarePath) {
  // A 2 m square, 10 steps per side: 8 m.
  std::vector<PoseSample> poses;
  const double cx[5] = {0, 2, 2, 0, 0}, cy[5] = {0, 0, 2, 2, 0};
  for (int side = 0; side < 4; ++side) {
    for (int k = 0; k < 10; ++k) {
      const double f = k / 10.0;
      poses.push_back(at(0, cx[side] + f * (cx[side + 1] - cx[side]),
                         cy[side] + f * (cy[side + 1] - cy[side])));
    }
  }
  poses.push_back(at(0, 0, 0));
  EXPECT_NEAR(path_length_m(poses), 8.0, 1e-12);
}

TEST(Metrics, ContactsPer100mAndCollisionFree) {
  const sim::World w = sim::load_world_string(test::room_yaml(), "room.yaml", ".");
  Track t;
  t.duration_s = 10;
  for (int k = 0; k <= 100; ++k) t.poses.push_back(at(0.1 * k, 1.0 + 0.02 * k, 2.0));  // 2 m
  EpisodeMetrics m = compute_episode_metrics(t, w);
  EXPECT_EQ(m.contacts, 0);
  EXPECT_TRUE(m.collision_free);
  EXPECT_EQ(m.contacts_per_100m, 0.0);
  // No frames: the prediction measures are absent, not zero.
  EXPECT_TRUE(std::isnan(m.cell0_mse));
  EXPECT_EQ(m.blocked_ahead.frames, 0);
  EXPECT_TRUE(std::isnan(m.blocked_ahead_rates.right));
  t.contacts.resize(3);
  m = compute_episode_metrics(t, w);
  EXPECT_EQ(m.contacts, 3);
  EXPECT_FALSE(m.collision_free);
  EXPECT_NEAR(m.distance_m, 2.0, 1e-9);
  EXPECT_NEAR(m.contacts_per_100m, 150.0, 1e-6);  // 3 contacts in 2 m
  // Contacts without distance: infinitely many per 100 m, not a division by zero.
  t.poses.resize(1);
  m = compute_episode_metrics(t, w);
  EXPECT_TRUE(std::isinf(m.contacts_per_100m));
}

TEST(Metrics, BlockedTimeCountsSlowIntervals) {
  // 20 Hz: 20 intervals at 1 m/s, 10 at 0 (turning), 10 at 0.04 (below 0.05), 10 at 0.06.
  std::vector<PoseSample> poses;
  double t = 0;
  auto add = [&](int n, double v) {
    for (int k = 0; k < n; ++k, t += 0.05) poses.push_back(at(t, 0, 0, v));
  };
  add(20, 1.0);
  add(10, 0.0);
  add(10, -0.04);
  add(10, 0.06);
  poses.push_back(at(t, 0, 0, 1.0));
  EXPECT_NEAR(blocked_seconds(poses), 1.0, 1e-9);  // 20 intervals of 0.05 s
  std::vector<DriveSample> drives(3);
  drives[0].t_s = 0;
  drives[0].linear_mps = 0;
  drives[1].t_s = 0.5;
  drives[1].linear_mps = 1;
  drives[2].t_s = 1.0;
  EXPECT_NEAR(commanded_blocked_seconds(drives), 0.5, 1e-12);
}

TEST(Metrics, CoverageOfAStraightLineInASquareRoom) {
  const sim::World w = sim::load_world_string(test::room_yaml(), "room.yaml", ".");
  const FloorGrid g = make_floor_grid(w);
  // 16 x 16 cells over 4 m; centres 0.125 m from a wall are closer than the radius 0.25 m.
  EXPECT_EQ(g.nx, 16);
  EXPECT_EQ(g.ny, 16);
  EXPECT_EQ(g.reachable_count, 14 * 14);
  // From (1, 2) to (3, 2): centres at y 1.875 and 2.125, x 1.125..2.875 (8) plus one beyond
  // each end (0.177 m from the end point): 2 x 10 cells.
  std::vector<PoseSample> poses;
  for (int k = 0; k <= 40; ++k) poses.push_back(at(0, 1.0 + 0.05 * k, 2.0));
  const Coverage c = floor_coverage(g, poses);
  EXPECT_EQ(c.visited, 20);
  EXPECT_NEAR(c.fraction, 20.0 / 196.0, 1e-12);
}

TEST(Metrics, ReachableFloorIsFloodFilledFromTheSpawn) {
  const sim::World w = sim::load_world_string(test::room_yaml(true), "room.yaml", ".");
  const FloorGrid g = make_floor_grid(w);
  // The partition at x = 2 leaves 6 free columns on each side; spawn (1, 1) is in the west.
  EXPECT_EQ(g.reachable_count, 6 * 14);
  std::vector<PoseSample> east = {at(0, 3, 2)};
  EXPECT_EQ(floor_coverage(g, east).visited, 0);  // the east half is not reachable floor
}

TEST(Allocentric, CellLookingAtCompassDirections) {
  // Heading East: cell 0 looks East, North is a quarter turn counter-clockwise.
  EXPECT_EQ(compass_cells(0.0, 8), (std::array<int, 4>{0, 2, 4, 6}));
  // Heading North: East is a quarter turn clockwise = cell 6 of 8.
  EXPECT_EQ(compass_cells(kPi / 2, 8), (std::array<int, 4>{6, 0, 2, 4}));
  EXPECT_EQ(compass_cells(kPi, 12), (std::array<int, 4>{6, 9, 0, 3}));
  EXPECT_EQ(compass_cells(-kPi / 2, 24), (std::array<int, 4>{6, 12, 18, 0}));
  // 40 degrees: East is -40 deg = -0.89 cells of 45 deg -> cell 7; North is 50 deg -> cell 1.
  EXPECT_EQ(egocentric_cell_for_direction(0.0, 40 * kPi / 180, 8), 7);
  EXPECT_EQ(egocentric_cell_for_direction(kPi / 2, 40 * kPi / 180, 8), 1);
  EXPECT_EQ(egocentric_cell_for_direction(0.0, 0.0, 0), -1);
}

TEST(Metrics, FrontCellsWithin45Degrees) {
  EXPECT_EQ(front_cells(8), (std::vector<int>{0, 1, 7}));
  EXPECT_EQ(front_cells(12), (std::vector<int>{0, 1, 11}));
  EXPECT_EQ(front_cells(24), (std::vector<int>{0, 1, 2, 3, 21, 22, 23}));
}

FrameSample frame(const std::vector<float>& p, const std::vector<float>& t, float stored_loss) {
  FrameSample f;
  f.count = static_cast<int>(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    f.predicted[i] = p[i];
    f.target[i] = t[i];
  }
  f.loss = stored_loss;
  return f;
}

TEST(Metrics, MseFrontMseAndTheMeanBaseline) {
  const sim::World w = sim::load_world_string(test::room_yaml(), "room.yaml", ".");
  Track t;
  t.cell_count = 8;
  t.poses.push_back(at(0, 1, 1));
  // Frame 1: error 0.5 on cell 0 only -> 0.25 / 8. Frame 2: error 0.25 on cell 4 -> 0.0625/8.
  // Stored losses are deliberately wrong: the metrics recompute from the arrays.
  t.frames.push_back(frame({1.0f, 0, 0, 0, 0, 0, 0, 0}, {0.5f, 0, 0, 0, 0, 0, 0, 0}, 9.0f));
  t.frames.push_back(frame({0, 0, 0, 0, 0.25f, 0, 0, 0}, {0, 0, 0, 0, 0, 0, 0, 0}, 9.0f));
  const EpisodeMetrics m = compute_episode_metrics(t, w);
  EXPECT_EQ(m.frames, 2);
  EXPECT_NEAR(m.mse, (0.25 / 8 + 0.0625 / 8) / 2, 1e-9);
  EXPECT_NEAR(m.stored_mse, 9.0, 1e-9);
  ASSERT_EQ(m.per_cell_mse.size(), 8u);
  EXPECT_NEAR(m.per_cell_mse[0], 0.125, 1e-9);
  EXPECT_NEAR(m.per_cell_mse[4], 0.03125, 1e-9);
  EXPECT_NEAR(m.per_cell_mse[1], 0.0, 1e-12);
  // Cell 0 alone: 0.5^2 in frame 1, 0 in frame 2.
  EXPECT_NEAR(m.cell0_mse, 0.125, 1e-9);
  // Front cells 0, 1, 7 over 2 frames: only cell 0 of frame 1 errs.
  EXPECT_NEAR(m.front_mse, 0.25 / 6, 1e-9);
  // Mean baseline: cell 0 targets 0.5 and 0 -> variance 0.0625; other cells constant.
  EXPECT_NEAR(m.baseline_mean_mse, 0.0625 / 8, 1e-9);
}

TEST(BlockedAhead, RuleOfARunIsItsDrivingPolicyOnBoundaryCells) {
  EXPECT_EQ(blocked_ahead_rule("clearance", "b8"), BlockedAheadRule::kClearance);
  EXPECT_EQ(blocked_ahead_rule("paper", "b12"), BlockedAheadRule::kPaper);
  EXPECT_EQ(blocked_ahead_rule("paper", "b24"), BlockedAheadRule::kPaper);
  // The baselines do not drive by the prediction; grid cells are driven by the laser.
  EXPECT_EQ(blocked_ahead_rule("laser", "b8"), BlockedAheadRule::kNone);
  EXPECT_EQ(blocked_ahead_rule("blind", "b8"), BlockedAheadRule::kNone);
  EXPECT_EQ(blocked_ahead_rule("clearance", "g24"), BlockedAheadRule::kNone);
  EXPECT_EQ(blocked_ahead_rule("clearance", ""), BlockedAheadRule::kNone);
  EXPECT_EQ(blocked_ahead_rule("", "b8"), BlockedAheadRule::kNone);
  EXPECT_EQ(blocked_ahead_rule_name(BlockedAheadRule::kClearance), "clearance");
  EXPECT_EQ(blocked_ahead_rule_name(BlockedAheadRule::kPaper), "paper");
  EXPECT_EQ(blocked_ahead_rule_name(BlockedAheadRule::kNone), "");
  EXPECT_FALSE(blocked_ahead(BlockedAheadRule::kNone, std::vector<float>(8, 1.0f)));
}

// The decision of a fresh policy on one frame: what the analysis' rule must reproduce.
bool clearance_policy_blocked(const std::vector<float>& a) {
  fw::nav::ClearancePolicy p;
  p.step(a, 0.05);
  return p.blocked();
}
bool paper_policy_blocked(const std::vector<float>& a) {
  fw::nav::CnnPaperPolicy p;
  p.step(a, 0.05);
  return p.blocked();
}

TEST(BlockedAhead, ClearanceRuleIsACentreCellAtTheBlockActivation) {
  const fw::nav::ClearancePolicyConfig config{};
  const float on = static_cast<float>(config.block_activation) + 0.01f;
  const float off = static_cast<float>(config.block_activation) - 0.01f;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  auto with = [](int d, int cell, float value) {
    std::vector<float> a(static_cast<std::size_t>(d), 0.1f);
    a[static_cast<std::size_t>(cell)] = value;
    return a;
  };
  struct Case {
    std::vector<float> a;
    bool blocked;
  };
  const std::vector<Case> cases = {
      {with(8, 0, on), true},    {with(8, 0, off), false},
      {with(8, 1, 1.0f), false},  // 45 degrees: beside the path, not ahead (centre is +-20)
      {with(8, 7, 1.0f), false}, {with(8, 0, 1.5f), true},    // clamped to 1
      {with(12, 0, on), true},   {with(12, 1, 1.0f), false},  // 30 degrees
      {with(24, 1, on), true},                                // 15 degrees: a centre cell of b24
      {with(24, 23, on), true},  {with(24, 2, 1.0f), false},  // 30 degrees
      {with(8, 4, nan), true},                                // a NaN anywhere reads as blocked
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    EXPECT_EQ(blocked_ahead(BlockedAheadRule::kClearance, cases[i].a), cases[i].blocked) << i;
    EXPECT_EQ(clearance_policy_blocked(cases[i].a), cases[i].blocked) << "policy, case " << i;
  }
  EXPECT_TRUE(blocked_ahead(BlockedAheadRule::kClearance, std::span<const float>()));
}

TEST(BlockedAhead, PaperRuleIsTheFrontMeanAboveTheMeanOfAllCells) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  struct Case {
    std::vector<float> a;
    bool blocked;
  };
  const std::vector<Case> cases = {
      {std::vector<float>(8, 1.0f), false},  // all saturated: the relative rule sees no wall
      {{0.6f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f}, true},
      {{0.5f, 0.5f, 0.9f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f}, false},  // cell 2 (90 deg) not front
      {{0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.6f}, true},   // cell 7 (-45 deg) is
      {{0.1f, 0.1f, 0.1f, 0.1f, 0.1f, 0.1f, 0.1f, 0.1f, 0.1f, 0.1f, 0.1f, 0.4f}, true},
      {{0.5f, 0.5f, 0.5f, 0.5f, nan, 0.5f, 0.5f, 0.5f}, true},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    EXPECT_EQ(blocked_ahead(BlockedAheadRule::kPaper, cases[i].a), cases[i].blocked) << i;
    EXPECT_EQ(paper_policy_blocked(cases[i].a), cases[i].blocked) << "policy, case " << i;
  }
}

TEST(BlockedAhead, CountsAndRatesOfKnownFrames) {
  const fw::nav::ClearancePolicyConfig config{};
  const float on = static_cast<float>(config.block_activation) + 0.05f;
  // 4 truly blocked frames (cell 0 on), 6 open ones, and a frame without cells (skipped).
  std::vector<FrameSample> frames;
  for (int i = 0; i < 10; ++i) {
    std::vector<float> target(8, 0.1f);
    if (i < 4) target[0] = on;
    frames.push_back(frame(target, target, 0));
  }
  frames.push_back(FrameSample{});
  const auto rule = BlockedAheadRule::kClearance;

  // Predictions equal to the targets: every decision right.
  BlockedAheadCounts c = count_blocked_ahead(rule, frames);
  EXPECT_EQ(c.frames, 10);
  EXPECT_EQ(c.right, 10);
  EXPECT_EQ(c.truly_blocked, 4);
  BlockedAheadRates r = blocked_ahead_rates(c);
  EXPECT_DOUBLE_EQ(r.right, 1.0);
  EXPECT_DOUBLE_EQ(r.false_open, 0.0);
  EXPECT_DOUBLE_EQ(r.false_blocked, 0.0);

  // The prediction always open: every truly blocked frame is a false open.
  for (FrameSample& f : frames) f.predicted.fill(0.0f);
  c = count_blocked_ahead(rule, frames);
  EXPECT_EQ(c.false_open, 4);
  EXPECT_EQ(c.false_blocked, 0);
  r = blocked_ahead_rates(c);
  EXPECT_DOUBLE_EQ(r.right, 0.6);
  EXPECT_DOUBLE_EQ(r.false_open, 1.0);
  EXPECT_DOUBLE_EQ(r.false_blocked, 0.0);

  // Always blocked: every truly open frame is a false block.
  for (FrameSample& f : frames) f.predicted.fill(1.0f);
  r = blocked_ahead_rates(count_blocked_ahead(rule, frames));
  EXPECT_DOUBLE_EQ(r.right, 0.4);
  EXPECT_DOUBLE_EQ(r.false_open, 0.0);
  EXPECT_DOUBLE_EQ(r.false_blocked, 1.0);

  // Through the episode metrics, with the rule in the options; none: nothing decided.
  const sim::World w = sim::load_world_string(test::room_yaml(), "room.yaml", ".");
  Track t;
  t.cell_count = 8;
  t.poses.push_back(at(0, 1, 1));
  t.frames = frames;
  for (FrameSample& f : t.frames) f.predicted.fill(0.0f);
  MetricsOptions options;
  options.blocked_ahead_rule = rule;
  EpisodeMetrics m = compute_episode_metrics(t, w, options);
  EXPECT_EQ(m.blocked_ahead_rule, "clearance");
  EXPECT_EQ(m.blocked_ahead.frames, 10);
  EXPECT_DOUBLE_EQ(m.blocked_ahead_rates.false_open, 1.0);
  m = compute_episode_metrics(t, w);
  EXPECT_EQ(m.blocked_ahead_rule, "");
  EXPECT_EQ(m.blocked_ahead.frames, 0);
  EXPECT_TRUE(std::isnan(m.blocked_ahead_rates.right));

  // No truly blocked frame: the false-open rate has no denominator.
  frames.resize(4);
  for (FrameSample& f : frames) f.target.fill(0.1f);
  r = blocked_ahead_rates(count_blocked_ahead(rule, frames));
  EXPECT_TRUE(std::isnan(r.false_open));
  EXPECT_DOUBLE_EQ(r.false_blocked, 1.0);
}

}  // namespace
}  // namespace bcnav::tools::analysis
