// The manifest round trip, and results from a small synthetic experiment folder: test episodes
// of b8 and the laser baseline, training runs, and runs that failed or never ran; and the
// navigation measures (blocked ahead, coverage and blocked time against the laser) on episodes
// whose answers are known exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "firmware_like/nav/clearance_policy.hpp"
#include "tests/support/synthetic_experiment.hpp"
#include "tests/support/synthetic_run.hpp"
#include "tools/analysis/manifest.hpp"
#include "tools/analysis/results.hpp"

namespace bcnav::tools::analysis {
namespace {

namespace fs = std::filesystem;

TEST(Manifest, RoundTrip) {
  const fs::path d = test::fresh_test_dir("manifest");
  Manifest m;
  m.protocol = "smoke";
  m.segment_s = 12.5;
  m.train_worlds = {"train_open_square", "train_l_shape"};
  m.test_worlds = {"test_maze"};
  m.variants = {"b8", "b12"};
  m.seeds = {1, 7};
  m.started_utc = "2024-01-02T03:04:05Z";
  RunEntry r;
  r.id = "b8/seed7/test/test_maze-e0";
  r.variant = "b8";
  r.seed = 7;
  r.phase = "test";
  r.status = "failed";
  r.error = "bcnav-sim exited 1";
  r.duration_s = 30;
  m.runs = {r};
  write_manifest(m, (d / "experiment.json").string());
  const Manifest back = read_manifest((d / "experiment.json").string());
  EXPECT_EQ(back.protocol, "smoke");
  EXPECT_DOUBLE_EQ(back.segment_s, 12.5);
  EXPECT_EQ(back.train_worlds, m.train_worlds);
  EXPECT_EQ(back.seeds, m.seeds);
  ASSERT_EQ(back.runs.size(), 1u);
  EXPECT_EQ(back.runs[0].id, r.id);
  EXPECT_EQ(back.runs[0].seed, 7u);
  EXPECT_EQ(back.runs[0].status, "failed");
  EXPECT_EQ(back.runs[0].error, r.error);
  EXPECT_THROW(read_manifest((d / "missing.json").string()), std::runtime_error);
}

// The synthetic experiment: b8 in the room "ana_room".
class Experiment : public test::SyntheticExperiment {
 protected:
  Experiment() : SyntheticExperiment("experiment", "ana_room") { m_.variants = {"b8"}; }

  // A test episode: 10 s at 20 Hz driving east at `speed` from (1, 2), `contacts` contact
  // begins, every frame predicting `err` above the target on every cell of 8.
  void write_episode(const RunEntry& r, double speed, int contacts, float err,
                     int interventions = 0) {
    test::McapRun run(recording_path(r));
    for (int k = 0; k <= 200; ++k) {
      const double t = 0.05 * k;
      run.pose(t, 1.0 + std::min(2.0, speed * t), 2.0, 0.0, speed);
      if (k < contacts) run.contact(t + 0.01, msg::CONTACT_BEGIN);
      if (k % 10 == 0) {
        const float tgt = k % 20 == 0 ? 0.2f : 0.6f;
        run.activations(t, msg::CELLS_B8, std::vector<float>(8, tgt + err),
                        std::vector<float>(8, tgt), 0);
      }
      run.tick(t);
    }
    test::EventLogWriter log(event_log_path(r));
    for (int i = 1; i <= interventions; ++i) log.row("intervention", 1.0 * i, i);
  }

  // A test episode of 10 s at 20 Hz along y = 2 from x = 1: standing still (forward speed 0)
  // for `still_ticks` ticks, then east at `speed`; a camera frame every 10 ticks (21 frames),
  // frame i's 8 predicted and target cells from `cells(i)`.
  using Cells = std::pair<std::vector<float>, std::vector<float>>;
  void write_drive(const RunEntry& r, int still_ticks, double speed,
                   const std::function<Cells(int)>& cells) {
    test::McapRun run(recording_path(r));
    for (int k = 0; k <= 200; ++k) {
      const double t = 0.05 * k;
      const double x = 1.0 + speed * 0.05 * std::max(0, k - still_ticks);
      run.pose(t, x, 2.0, 0.0, k < still_ticks ? 0.0 : speed);
      if (k % 10 == 0) {
        const auto [predicted, target] = cells(k / 10);
        run.activations(t, msg::CELLS_B8, predicted, target, 0);
      }
      run.tick(t);
    }
    test::EventLogWriter log(event_log_path(r));
  }

  void write_training(const RunEntry& r, const std::vector<double>& losses, int interventions) {
    {
      test::McapRun run(recording_path(r));
      for (int k = 0; k <= 20; ++k) {
        run.pose(0.05 * k, 1.0, 1.0, 0.0, 0.0);
        run.tick(0.05 * k);
      }
    }
    test::EventLogWriter log(event_log_path(r));
    for (std::size_t i = 0; i < losses.size(); ++i)
      log.row("train", 0.5 * static_cast<double>(i), losses[i], static_cast<double>(i + 1));
    for (int i = 1; i <= interventions; ++i) log.row("intervention", 1.0 * i, i);
  }
};

TEST_F(Experiment, ResultsFromASyntheticExperiment) {
  // Training: cycle 1 losses fall 1.0 -> 0.1 (10 rows), cycle 3 steady at 0.04, 2 interventions.
  std::vector<double> c1;
  for (int i = 0; i < 10; ++i) c1.push_back(1.0 - 0.1 * i);
  write_training(add_run("b8/seed1/train/c1", "b8", "train", 1, "done"), c1, 0);
  write_training(add_run("b8/seed1/train/c3", "b8", "train", 3, "done"),
                 std::vector<double>(10, 0.04), 2);
  // Tests: b8 two episodes (one clean, one with a contact), laser clean; plus a failed, an
  // interrupted and a pending run, and a done run whose recording is missing.
  write_episode(add_run("b8/seed1/test/e0", "b8", "test", 0, "done"), 1.0, 0, 0.1f);
  auto& e1 = add_run("b8/seed1/test/e1", "b8", "test", 0, "done");
  e1.episode = 1;
  write_episode(e1, 0.5, 1, 0.1f, 3);
  write_episode(add_run("laser/seed1/test/e0", "laser", "test", 0, "done"), 1.0, 0, 0.0f);
  add_run("b12/seed1/test/e0", "b12", "test", 0, "failed").error = "bcnav-controller exited 2";
  add_run("b12/seed1/test/e1", "b12", "test", 0, "interrupted");
  add_run("b12/seed1/test/e2", "b12", "test", 0, "pending");
  add_run("blind/seed1/test/e0", "blind", "test", 0, "done");  // files never written

  const Results r = compute_results(m_, dir_.string());
  EXPECT_EQ(r.runs_total, 9);
  EXPECT_EQ(r.runs_used, 5);
  ASSERT_EQ(r.skipped.size(), 4u);
  EXPECT_EQ(r.skipped[0].id, "b12/seed1/test/e0");
  EXPECT_EQ(r.skipped[0].status, "failed");
  EXPECT_EQ(r.skipped[0].error, "bcnav-controller exited 2");
  EXPECT_EQ(r.skipped[1].status, "interrupted");
  EXPECT_EQ(r.skipped[2].status, "pending");
  EXPECT_EQ(r.skipped[3].status, "unreadable");
  EXPECT_NE(r.skipped[3].error.find("run.mcap"), std::string::npos) << r.skipped[3].error;

  ASSERT_EQ(r.episodes.size(), 3u);
  ASSERT_EQ(r.groups.size(), 2u);
  const GroupResult& b8 = r.groups[0];
  EXPECT_EQ(b8.variant, "b8");
  EXPECT_EQ(b8.world, "ana_room");
  EXPECT_EQ(b8.episodes, 2);
  EXPECT_EQ(b8.collision_free, 1);
  EXPECT_EQ(b8.contacts, 1);
  EXPECT_NEAR(b8.distance_m, 4.0, 1e-9);  // 2 m each (the second at 0.5 m/s reaches 3 m at 4 s)
  EXPECT_NEAR(b8.contacts_per_100m, 25.0, 1e-6);
  EXPECT_NEAR(b8.mse, 0.01, 1e-6);  // every cell 0.1 off
  // Targets 0.2 (11 frames) and 0.6 (10 frames): variance 0.4^2 * p * (1 - p) per cell.
  EXPECT_NEAR(b8.baseline_mean_mse, 0.16 * 11.0 * 10.0 / (21.0 * 21.0), 1e-6);
  EXPECT_EQ(b8.interventions, 3);
  // The synthetic poses report a constant forward speed >= 0.5 m/s: never blocked.
  EXPECT_NEAR(b8.blocked_s, 0.0, 1e-9);
  EXPECT_GT(b8.coverage, 0.0);
  EXPECT_NEAR(b8.cell0_mse, 0.01, 1e-6);
  // Targets 0.2 / 0.6 and predictions 0.3 / 0.7 are all open for the clearance rule.
  EXPECT_EQ(b8.blocked_ahead_rule, "clearance");
  EXPECT_EQ(b8.blocked_ahead.frames, 42);
  EXPECT_DOUBLE_EQ(b8.blocked_ahead_rates.right, 1.0);
  EXPECT_TRUE(std::isnan(b8.blocked_ahead_rates.false_open));  // nothing truly blocked
  // Only e0 has a laser episode (the laser ran episode 0 only), and drove the same track.
  EXPECT_EQ(b8.laser_episodes, 1);
  EXPECT_DOUBLE_EQ(b8.coverage_vs_laser, 1.0);
  EXPECT_NEAR(b8.blocked_vs_laser, 0.0, 1e-12);
  ASSERT_EQ(r.variants.size(), 2u);
  EXPECT_EQ(r.variants[1].variant, "laser");
  EXPECT_EQ(r.variants[1].collision_free, 1);

  // Training summary: cycle 1 first/last 10% = first/last row (10 rows).
  const TrainingResult* c1r = nullptr;
  const TrainingResult* c3r = nullptr;
  const TrainingResult* all = nullptr;
  for (const TrainingResult& t : r.training) {
    if (t.cycle == 1) c1r = &t;
    if (t.cycle == 3) c3r = &t;
    if (t.cycle == 0) all = &t;
  }
  ASSERT_TRUE(c1r && c3r && all);
  EXPECT_NEAR(c1r->first10_loss, 1.0, 1e-9);
  EXPECT_NEAR(c1r->last10_loss, 0.1, 1e-9);
  EXPECT_EQ(c3r->interventions, 2);
  EXPECT_EQ(all->samples, 20u);
  EXPECT_NEAR(all->first10_loss, (1.0 + 0.9) / 2, 1e-9);
  EXPECT_NEAR(all->last10_loss, 0.04, 1e-9);

  // Targets, 8 per variant b8, b12, b24: b8 fails contacts/100 m and collision-free and passes
  // the rest; b12 and b24 are not tested.
  ASSERT_EQ(r.targets.size(), 24u);
  const std::vector<std::string> metrics = {
      "contacts_per_100m", "collision_free_fraction", "coverage_vs_laser", "blocked_vs_laser",
      "cell0_mse",         "blocked_ahead_right",     "front_mse",         "mse"};
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(r.targets[i].variant, "b8");
    EXPECT_EQ(r.targets[i].metric, metrics[i]);
    EXPECT_TRUE(r.targets[i].evaluated) << metrics[i];
    EXPECT_EQ(r.targets[i].pass, i >= 2) << metrics[i];
    EXPECT_EQ(r.targets[8 + i].variant, "b12");
    EXPECT_FALSE(r.targets[8 + i].evaluated);
    EXPECT_TRUE(std::isnan(r.targets[8 + i].measured));
    EXPECT_EQ(r.targets[16 + i].variant, "b24");
  }
  EXPECT_NEAR(r.targets[7].measured, 0.01, 1e-6);  // the MSE, below the mean baseline's 0.04
  // Claims: computed, never assumed.
  ASSERT_EQ(r.claims.size(), 4u);
  EXPECT_EQ(r.claims[0].verdict, "not reproduced");  // b8 has 25 contacts/100 m
  EXPECT_EQ(r.claims[1].verdict, "not tested");      // no b24
  EXPECT_EQ(r.claims[2].verdict, "reproduced");      // last 10% 0.04
  EXPECT_EQ(r.claims[3].verdict, "not tested");      // no g24

  write_results(r, dir_.string());
  ASSERT_TRUE(fs::exists(dir_ / "results.json"));
  ASSERT_TRUE(fs::exists(dir_ / "results.md"));
  std::ifstream in((dir_ / "results.json").string());
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["skipped"].size(), 4u);
  EXPECT_EQ(j["groups"][0]["contacts"], 1);
  EXPECT_EQ(j["claims"].size(), 4u);
  // The laser baseline decides nothing by the prediction.
  EXPECT_EQ(r.variants[1].blocked_ahead_rule, "");
  EXPECT_TRUE(std::isnan(r.variants[1].blocked_ahead_rates.right));
  const std::string table = format_results_table(r);
  EXPECT_NE(table.find("b12/seed1/test/e2 [pending]"), std::string::npos) << table;
  EXPECT_NE(table.find("laser"), std::string::npos);
  for (std::size_t a = 0, b; a < table.size(); a = b + 1) {
    b = table.find('\n', a);
    if (b == std::string::npos) b = table.size();
    // The tables fit 120 columns (claim lines are prose and may wrap).
    const std::string line = table.substr(a, b - a);
    if (line.rfind("  [", 0) != 0) {
      EXPECT_LE(line.size(), 120u) << line;
    }
  }
}

TEST_F(Experiment, NavigationMeasuresAgainstTheLaserAreExact) {
  // Two test worlds. In A, b8 drives exactly the laser's track and predicts the targets; in B
  // it stands still for 5 s then covers half the laser's path, and always predicts open.
  std::ofstream((dir_ / "room_b.yaml").string()) << test::room_yaml(false, "ana_room_b");
  const fw::nav::ClearancePolicyConfig config{};
  const float on = static_cast<float>(config.block_activation) + 0.05f;
  // Frame i: cell 0 blocked ahead on even frames (11 of 21), open on odd ones (10).
  auto target = [&](int i) {
    std::vector<float> t(8, 0.1f);
    if (i % 2 == 0) t[0] = on;
    return t;
  };
  auto exact = [&](int i) { return Cells{target(i), target(i)}; };
  auto always_open = [&](int i) { return Cells{std::vector<float>(8, 0.0f), target(i)}; };
  auto in_b = [](RunEntry& r) {
    r.world = "ana_room_b";
    r.world_path = "room_b.yaml";
  };
  write_drive(add_run("b8/seed1/test/a-e0", "b8", "test", 0, "done"), 0, 0.2, exact);
  write_drive(add_run("laser/seed1/test/a-e0", "laser", "test", 0, "done"), 0, 0.2, exact);
  RunEntry& b = add_run("b8/seed1/test/b-e0", "b8", "test", 0, "done");
  in_b(b);
  b.policy = "";  // an older manifest: the experiment's policy applies
  m_.policy = "clearance";
  write_drive(b, 100, 0.2, always_open);
  RunEntry& lb = add_run("laser/seed1/test/b-e0", "laser", "test", 0, "done");
  in_b(lb);
  write_drive(lb, 0, 0.2, exact);

  const Results r = compute_results(m_, dir_.string());
  ASSERT_TRUE(r.skipped.empty()) << r.skipped[0].error;
  ASSERT_EQ(r.groups.size(), 4u);
  const GroupResult& a = r.groups[0];
  const GroupResult& gb = r.groups[2];
  ASSERT_EQ(a.world, "ana_room");
  ASSERT_EQ(gb.world, "ana_room_b");
  ASSERT_EQ(gb.variant, "b8");

  // A: predictions equal the targets, the track equals the laser's.
  EXPECT_EQ(a.blocked_ahead.frames, 21);
  EXPECT_EQ(a.blocked_ahead.truly_blocked, 11);
  EXPECT_DOUBLE_EQ(a.blocked_ahead_rates.right, 1.0);
  EXPECT_DOUBLE_EQ(a.blocked_ahead_rates.false_open, 0.0);
  EXPECT_DOUBLE_EQ(a.blocked_ahead_rates.false_blocked, 0.0);
  EXPECT_DOUBLE_EQ(a.cell0_mse, 0.0);
  EXPECT_DOUBLE_EQ(a.mse, 0.0);
  EXPECT_DOUBLE_EQ(a.front_mse, 0.0);
  EXPECT_EQ(a.laser_episodes, 1);
  EXPECT_DOUBLE_EQ(a.coverage_vs_laser, 1.0);
  EXPECT_NEAR(a.blocked_vs_laser, 0.0, 1e-12);

  // B: always open, so every truly blocked frame is a false open and the 10 open ones right.
  EXPECT_EQ(gb.blocked_ahead_rule, "clearance");
  EXPECT_DOUBLE_EQ(gb.blocked_ahead_rates.right, 10.0 / 21.0);
  EXPECT_DOUBLE_EQ(gb.blocked_ahead_rates.false_open, 1.0);
  EXPECT_DOUBLE_EQ(gb.blocked_ahead_rates.false_blocked, 0.0);
  const double on2 = static_cast<double>(on) * on, low2 = static_cast<double>(0.1f) * 0.1f;
  EXPECT_NEAR(gb.cell0_mse, (11 * on2 + 10 * low2) / 21, 1e-9);
  // 1 m of the laser's 2 m along the same line: 12 of its 20 floor cells (metrics test);
  // blocked 5 of 10 s against the laser's 0.
  EXPECT_NEAR(gb.laser_coverage, 20.0 / 196.0, 1e-12);
  EXPECT_NEAR(gb.coverage_vs_laser, 12.0 / 20.0, 1e-12);
  EXPECT_NEAR(gb.laser_blocked_fraction, 0.0, 1e-12);
  EXPECT_NEAR(gb.blocked_vs_laser, 0.5, 1e-6);

  // Per variant: frames and matched episodes pooled.
  ASSERT_EQ(r.variants.size(), 2u);
  const GroupResult& v = r.variants[0];
  EXPECT_EQ(v.variant, "b8");
  EXPECT_EQ(v.blocked_ahead.frames, 42);
  EXPECT_DOUBLE_EQ(v.blocked_ahead_rates.right, 31.0 / 42.0);
  EXPECT_DOUBLE_EQ(v.blocked_ahead_rates.false_open, 0.5);
  EXPECT_DOUBLE_EQ(v.blocked_ahead_rates.false_blocked, 0.0);
  EXPECT_EQ(v.laser_episodes, 2);
  EXPECT_NEAR(v.coverage_vs_laser, (20.0 + 12.0) / (20.0 + 20.0), 1e-12);
  EXPECT_NEAR(v.blocked_vs_laser, 0.25, 1e-6);
  const GroupResult& laser = r.variants[1];
  EXPECT_EQ(laser.variant, "laser");
  EXPECT_DOUBLE_EQ(laser.coverage_vs_laser, 1.0);  // identical tracks
  EXPECT_NEAR(laser.blocked_vs_laser, 0.0, 1e-12);
  EXPECT_EQ(laser.blocked_ahead.frames, 0);

  // The targets of b8, with the measured values.
  auto target_of = [&](const std::string& variant,
                       const std::string& metric) -> const TargetCheck& {
    for (const TargetCheck& t : r.targets) {
      if (t.variant == variant && t.metric == metric) return t;
    }
    ADD_FAILURE() << "no target " << variant << " " << metric;
    return r.targets.front();
  };
  EXPECT_TRUE(target_of("b8", "contacts_per_100m").pass);
  EXPECT_TRUE(target_of("b8", "collision_free_fraction").pass);
  EXPECT_NEAR(target_of("b8", "coverage_vs_laser").measured, 0.8, 1e-12);
  EXPECT_TRUE(target_of("b8", "coverage_vs_laser").pass);  // >= 0.60
  EXPECT_NEAR(target_of("b8", "blocked_vs_laser").measured, 0.25, 1e-6);
  EXPECT_FALSE(target_of("b8", "blocked_vs_laser").pass);  // more than 15 points
  EXPECT_DOUBLE_EQ(target_of("b8", "blocked_ahead_right").measured, 31.0 / 42.0);
  EXPECT_FALSE(target_of("b8", "blocked_ahead_right").pass);
  EXPECT_FALSE(target_of("b8", "cell0_mse").pass);
  EXPECT_FALSE(target_of("b24", "coverage_vs_laser").evaluated);

  // results.md and the terminal table show them.
  write_results(r, dir_.string());
  std::ifstream in((dir_ / "results.md").string());
  const std::string md((std::istreambuf_iterator<char>(in)), {});
  for (const char* s :
       {"| cell 0 MSE |", "| blocked ahead right |", "| false-open |", "| coverage / laser |",
        "| blocked - laser (points) |", "| +50.0 |", "| 0.60 |", "| 100.0% of 11 |",
        "| blocked_ahead_right | >= 0.95 |", "not evaluated"}) {
    EXPECT_NE(md.find(s), std::string::npos) << s << "\n" << md;
  }
  const std::string table = format_results_table(r);
  EXPECT_NE(table.find("+25.0 pt"), std::string::npos) << table;
  EXPECT_NE(table.find("73.8%"), std::string::npos) << table;  // 31 / 42 right
}

}  // namespace
}  // namespace bcnav::tools::analysis
