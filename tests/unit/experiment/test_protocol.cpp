// The experiment's plan: which runs, in which order, with which weights and seeds.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>

#include "tools/experiment/protocol.hpp"

namespace ex = bcnav::tools::experiment;

namespace {

ex::Config smoke() {
  ex::Config c;
  c.protocol = "smoke";
  c.times = ex::protocol_times("smoke");
  c.domain = 42;
  return c;
}

bool has(const std::vector<std::string>& args, const std::string& flag, const std::string& value) {
  for (std::size_t i = 0; i + 1 < args.size(); ++i)
    if (args[i] == flag && args[i + 1] == value) return true;
  return false;
}
bool has_flag(const std::vector<std::string>& args, const std::string& flag) {
  return std::find(args.begin(), args.end(), flag) != args.end();
}

}  // namespace

TEST(ExperimentPlan, CnnCyclesAreTheLastOnes) {
  for (int n = 0; n <= 3; ++n) {
    ex::Config c = smoke();
    c.cnn_cycles = n;
    c.baselines = false;
    const auto runs = ex::plan_runs(c, [](const std::string&) { return 2; });
    int cnn = 0;
    for (const auto& r : runs) {
      if (r.entry.phase != "train") continue;
      const bool by_cnn = r.entry.cycle > 3 - n;
      EXPECT_EQ(r.entry.mode, by_cnn ? "train-cnn" : "train-laser") << n << " " << r.entry.id;
      cnn += by_cnn ? 1 : 0;
    }
    EXPECT_EQ(cnn, 5 * n);
  }
  ex::Config bad = smoke();
  bad.cnn_cycles = 4;
  EXPECT_THROW(ex::plan_runs(bad, [](const std::string&) { return 2; }), std::invalid_argument);
}

TEST(ExperimentPlan, ProtocolTimes) {
  EXPECT_EQ(ex::protocol_times("paper").segment_s, 180);
  EXPECT_EQ(ex::protocol_times("paper").episodes_per_world, 4);
  EXPECT_EQ(ex::protocol_times("default").test_episode_s, 30);
  EXPECT_EQ(ex::protocol_times("smoke").segment_s, 4);
  EXPECT_THROW(ex::protocol_times("fast"), std::invalid_argument);
}

TEST(ExperimentPlan, SmokeHasTrainingTestsAndBaselines) {
  const auto runs = ex::plan_runs(smoke(), [](const std::string&) { return 2; });
  ASSERT_EQ(runs.size(), 15u + 3u + 6u);
  std::set<std::string> ids;
  for (const auto& r : runs) ids.insert(r.entry.id);
  EXPECT_EQ(ids.size(), runs.size()) << "run ids must be unique";

  // Training: cycles in order, each over the five worlds; the last cycle CNN-driven.
  for (int i = 0; i < 15; ++i) {
    const auto& e = runs[i].entry;
    EXPECT_EQ(e.phase, "train");
    EXPECT_EQ(e.cycle, i / 5 + 1);
    EXPECT_EQ(e.world, ex::default_train_worlds()[i % 5]);
    EXPECT_EQ(e.mode, e.cycle < 3 ? "train-laser" : "train-cnn");
    EXPECT_TRUE(has_flag(runs[i].controller_args, "--score-untrained"));
    EXPECT_TRUE(has(runs[i].controller_args, "--domain", "42"));
    EXPECT_TRUE(has(runs[i].sim_args, "--min-readers", "2"));
  }
  // The weights chain: fresh, then each run loads the previous one's.
  EXPECT_TRUE(has(runs[0].controller_args, "--net-seed", "1"));
  EXPECT_TRUE(runs[0].entry.weights_in.empty());
  for (int i = 1; i < 15; ++i) {
    EXPECT_EQ(runs[i].entry.weights_in, runs[i - 1].entry.weights_out);
    EXPECT_TRUE(has(runs[i].controller_args, "--weights", runs[i - 1].entry.weights_out));
  }
  EXPECT_EQ(runs[4].copy_weights_to, "b8/seed1/weights/after_cycle1.bcnw");
  EXPECT_EQ(runs[9].copy_weights_to, "b8/seed1/weights/after_cycle2.bcnw");
  EXPECT_EQ(runs[14].copy_weights_to, "b8/seed1/weights/after_cycle3.bcnw");
  EXPECT_TRUE(runs[3].copy_weights_to.empty());

  // Tests load the end of training and save nothing.
  for (int i = 15; i < 18; ++i) {
    EXPECT_EQ(runs[i].entry.mode, "test");
    EXPECT_EQ(runs[i].entry.weights_in, "b8/seed1/weights/after_cycle3.bcnw");
    EXPECT_FALSE(has_flag(runs[i].controller_args, "--save-weights"));
  }
  // Baselines drive the same episodes: same world, spawn and simulation seed.
  for (int i = 18; i < 24; ++i) {
    const auto& b = runs[i];
    EXPECT_EQ(b.entry.variant, i < 21 ? "laser" : "blind");
    EXPECT_TRUE(has(b.controller_args, "--policy", b.entry.variant));
    EXPECT_TRUE(has(b.controller_args, "--cells", "b8"));
    EXPECT_FALSE(has_flag(b.controller_args, "--weights"));
    const auto& t = runs[15 + (i - 18) % 3];
    EXPECT_EQ(b.entry.world, t.entry.world);
    EXPECT_EQ(b.entry.spawn, t.entry.spawn);
    EXPECT_EQ(b.sim_seed, t.sim_seed);
  }
}

TEST(ExperimentPlan, SeedsAndSpawnsAreDerived) {
  ex::Config c = smoke();
  c.times.episodes_per_world = 3;
  c.seeds = {1, 2};
  c.cells = {"b8", "b12"};
  c.baselines = false;
  const auto runs = ex::plan_runs(c, [](const std::string&) { return 2; });
  ASSERT_EQ(runs.size(), 2u * 2u * (15u + 9u));
  std::set<std::uint64_t> seeds;
  for (const auto& r : runs)
    if (r.entry.variant == "b8" && r.entry.seed == 1) seeds.insert(r.controller_seed);
  EXPECT_EQ(seeds.size(), 24u) << "every run of a variant and seed has its own policy seed";
  // Episode e uses spawn e modulo the world's spawn count.
  EXPECT_EQ(runs[15].entry.spawn, 0);
  EXPECT_EQ(runs[16].entry.spawn, 1);
  EXPECT_EQ(runs[17].entry.spawn, 0);
  EXPECT_EQ(ex::plan_runs(c, [](const std::string&) { return 2; })[7].sim_seed, runs[7].sim_seed);
}

TEST(ExperimentPlan, WorldFilesAreNamedByTheirStem) {
  EXPECT_EQ(ex::world_name("/tmp/x/my_world.yaml"), "my_world");
  EXPECT_EQ(ex::world_name("test_maze"), "test_maze");
  ex::Config c = smoke();
  c.record = false;
  c.test_worlds = {"/w/custom.yaml"};
  const auto runs = ex::plan_runs(c, [](const std::string&) { return 0; });
  const auto& t = runs[15];
  EXPECT_EQ(t.entry.world, "custom");
  EXPECT_EQ(t.entry.world_path, "/w/custom.yaml");
  EXPECT_TRUE(has(t.sim_args, "--min-readers", "1"));
  EXPECT_TRUE(t.record_args.empty());
  EXPECT_TRUE(t.entry.recording.empty());
}

// What may run side by side (--jobs): a training chain in order, each test episode after the
// chain's last training run, baselines whenever.
TEST(ExperimentPlan, DependenciesChainTrainingAndHangTestsOnItsEnd) {
  ex::Config c = smoke();
  c.cells = {"b8", "b12"};
  const auto runs = ex::plan_runs(c, [](const std::string&) { return 3; });
  int last_train_b8 = -1, last_train_b12 = -1;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& r = runs[i];
    const auto& e = r.entry;
    int& last = e.variant == "b8" ? last_train_b8 : last_train_b12;
    if (e.variant == "laser" || e.variant == "blind") {
      EXPECT_EQ(r.depends_on, -1) << e.id;
    } else if (e.phase == "train") {
      EXPECT_EQ(r.depends_on, last) << e.id;  // -1 for the first of its chain
      if (r.depends_on >= 0) {
        EXPECT_EQ(runs[static_cast<std::size_t>(r.depends_on)].entry.weights_out, e.weights_in);
      }
      last = static_cast<int>(i);
    } else {
      EXPECT_EQ(r.depends_on, last) << e.id;
      EXPECT_GE(last, 0);
    }
    EXPECT_LT(r.depends_on, static_cast<int>(i));  // the plan order alone works too
  }
  EXPECT_EQ(last_train_b8, 14);
  EXPECT_EQ(last_train_b12, 14 + 3 + 15);
}

TEST(ExperimentPlan, OnDomainMovesEveryProcess) {
  const auto runs = ex::plan_runs(smoke(), [](const std::string&) { return 3; });
  const ex::PlannedRun moved = ex::on_domain(runs.front(), 77);
  EXPECT_TRUE(has(moved.controller_args, "--domain", "77"));
  EXPECT_TRUE(has(moved.sim_args, "--domain", "77"));
  EXPECT_TRUE(has(moved.record_args, "--domain", "77"));
  EXPECT_FALSE(has(moved.sim_args, "--domain", "42"));
  EXPECT_TRUE(has(runs.front().sim_args, "--domain", "42"));  // a copy: the plan is unchanged
}

// The scheduler's priority: a chain's head carries the whole chain and its longest test; a
// baseline only itself.
TEST(ExperimentPlan, CriticalPathIsTheLongestChainWaitingForARun) {
  ex::Config c = smoke();  // T = 4 s, tests of 5 s
  c.cells = {"b8", "b12"};
  const auto runs = ex::plan_runs(c, [](const std::string&) { return 3; });
  const auto path = ex::critical_path_s(runs);
  ASSERT_EQ(path.size(), runs.size());
  EXPECT_DOUBLE_EQ(path[0], 15 * 4.0 + 5.0);   // b8's first training run
  EXPECT_DOUBLE_EQ(path[14], 4.0 + 5.0);       // its last
  EXPECT_DOUBLE_EQ(path[15], 5.0);             // a test episode
  EXPECT_DOUBLE_EQ(path[18], 15 * 4.0 + 5.0);  // b12's first training run
  EXPECT_DOUBLE_EQ(path.back(), 5.0);          // a baseline
}

// The learner presets: `paper` adds nothing (the paper's network and camera); `replay` gives
// every run of a variant the ConvNet and the 64 px camera, the training runs the replay
// buffer with its file, and --learner-args override the preset's options of the same name.
TEST(ExperimentPlan, LearnerPresetsAndOverrides) {
  ex::Config c = smoke();
  c.learner = "paper";
  for (const auto& r : ex::plan_runs(c, [](const std::string&) { return 2; })) {
    EXPECT_FALSE(has_flag(r.controller_args, "--net"));
    EXPECT_FALSE(has_flag(r.sim_args, "--camera-width"));
    EXPECT_TRUE(has(r.controller_args, "--sampling", "ray"));
  }
  c.learner = "replay";
  c.sampling = "sector-min";
  c.learner_args = {"--updates", "3", "--net-input", "96", "--lr", "0.002"};
  const auto runs = ex::plan_runs(c, [](const std::string&) { return 2; });
  int train = 0, test = 0;
  for (const auto& r : runs) {
    EXPECT_TRUE(has(r.controller_args, "--net", "conv")) << r.entry.id;
    EXPECT_TRUE(has(r.controller_args, "--net-input", "96")) << r.entry.id;
    EXPECT_TRUE(has(r.controller_args, "--sampling", "sector-min")) << r.entry.id;
    EXPECT_TRUE(has(r.sim_args, "--camera-width", "96")) << r.entry.id;
    EXPECT_TRUE(has(r.sim_args, "--camera-height", "96")) << r.entry.id;
    EXPECT_EQ(std::count(r.controller_args.begin(), r.controller_args.end(), "--net-input"), 1);
    if (r.entry.phase == "train") {
      ++train;
      EXPECT_TRUE(has(r.controller_args, "--updates", "3"));
      EXPECT_EQ(std::count(r.controller_args.begin(), r.controller_args.end(), "--updates"), 1);
      EXPECT_TRUE(has(r.controller_args, "--lr", "0.002"));
      EXPECT_TRUE(has(r.controller_args, "--replay", "2000"));
      EXPECT_TRUE(has(r.controller_args, "--replay-file", r.entry.variant + "/seed1/replay.bin"));
    } else {
      ++test;
      EXPECT_FALSE(has_flag(r.controller_args, "--replay")) << r.entry.id;
      EXPECT_FALSE(has_flag(r.controller_args, "--updates")) << r.entry.id;
    }
  }
  EXPECT_EQ(train, 15);
  EXPECT_EQ(test, 9);
  EXPECT_THROW(ex::learner_preset("magic"), std::invalid_argument);
}
