// results.json: what write_results writes, read_results reads back unchanged - NaN and
// infinities included, which JSON cannot hold as numbers - and a malformed file is refused
// with its name and what is wrong.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "tools/analysis/results.hpp"

namespace bcnav::tools::analysis {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  return {std::istreambuf_iterator<char>(f), {}};
}

// Equal, NaN equal to NaN.
bool same(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || a == b;
}

GroupResult group(const std::string& variant, std::uint64_t seed, const std::string& world) {
  GroupResult g;
  g.variant = variant;
  g.seed = seed;
  g.world = world;
  g.episodes = 2;
  g.collision_free = 1;
  g.collision_free_fraction = 0.5;
  g.frames = 40;
  g.mse = 0.125;
  g.front_mse = kNaN;
  g.baseline_mean_mse = 1.0 / 3.0;
  g.per_cell_mse = {0.1, kNaN, 0.3};
  g.contacts = 3;
  g.distance_m = 0;
  g.contacts_per_100m = kInf;  // contacts without distance
  g.interventions = 4;
  g.duration_s = 60;
  g.blocked_s = 12.5;
  g.blocked_fraction = -kInf;  // not a value the analysis makes: the rule is the same for all
  g.coverage = 0.0625;
  g.cell0_mse = 0.03125;
  g.blocked_ahead_rule = "clearance";
  g.blocked_ahead = {40, 30, 8, 6, 4};
  g.blocked_ahead_rates = {0.75, 0.75, kNaN};
  g.laser_episodes = 2;
  g.laser_coverage = 0.125;
  g.coverage_vs_laser = 0.5;
  g.laser_blocked_fraction = kNaN;
  g.blocked_vs_laser = -0.25;
  return g;
}

// A Results with every kind of member, and a NaN or an infinity wherever a double can hold one.
Results sample() {
  Results r;
  r.protocol = "smoke";
  r.started_utc = "2024-01-02T03:04:05Z";
  r.bcnav_version = "0.1.0";
  r.bcnav_revision = "abc1234";
  r.runs_total = 5;
  r.runs_used = 3;
  r.skipped = {{"b12/seed1/test/e0", "failed", "bcnav-sim exited 1"}};
  EpisodeResult e;
  e.run_id = "b8/seed7/test/test_maze-e1";
  e.variant = "b8";
  e.seed = 7;
  e.world = "test_maze";
  e.episode = 1;
  e.metrics.duration_s = 30;
  e.metrics.frames = 20;
  e.metrics.cell_count = 8;
  e.metrics.mse = kNaN;
  e.metrics.stored_mse = 0.25;
  e.metrics.per_cell_mse = {kInf, 0.5, kNaN, -kInf};
  e.metrics.front = {7, 0, 1};
  e.metrics.front_mse = 0.75;
  e.metrics.baseline_mean_mse = 0.01;
  e.metrics.contacts = 2;
  e.metrics.distance_m = 0;
  e.metrics.contacts_per_100m = kInf;
  e.metrics.interventions = 1;
  e.metrics.blocked_s = 29.5;
  e.metrics.blocked_fraction = 29.5 / 30;
  e.metrics.commanded_blocked_s = 28;
  e.metrics.coverage = {3, 120, 0.025};
  e.metrics.collision_free = false;
  e.metrics.cell0_mse = 0.5;
  e.metrics.blocked_ahead_rule = "paper";
  e.metrics.blocked_ahead = {20, 15, 4, 4, 1};
  e.metrics.blocked_ahead_rates = {0.75, 1.0, 1.0 / 16};
  e.damage = {"chunk 3: bad CRC"};
  r.episodes = {e};
  r.groups = {group("b8", 7, "test_maze")};
  r.variants = {group("b8", 0, "all")};
  TrainingResult t;
  t.variant = "b8";
  t.seed = 7;
  t.cycle = 3;
  t.runs = 5;
  t.samples = 1ULL << 40;
  t.mean_loss = 0.1;
  t.first10_loss = kInf;
  t.last10_loss = kNaN;
  t.interventions = 9;
  t.contacts = 2;
  t.distance_m = 12.25;
  r.training = {t};
  r.targets = {{"b8", "contacts_per_100m", "<= 1", kInf, true, false},
               {"b12", "mse", "<= 0.03", kNaN, false, false}};
  r.claims = {{"a claim", "the numbers", "not reproduced"}};
  r.notes = {"a note", "another"};
  return r;
}

class ResultsJson : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("bcnav_results_json_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // results.json as written for sample(), changed by `edit`.
  std::string write_edited(void (*edit)(json&)) {
    write_results(sample(), dir_.string());
    json j = json::parse(slurp(dir_ / "results.json"));
    edit(j);
    const fs::path p = dir_ / "results.json";
    std::ofstream(p, std::ios::trunc) << j.dump(2);
    return p.string();
  }

  // read_results(path) throws, naming the file and `what`.
  void expect_refused(const std::string& path, const std::string& what) {
    try {
      read_results(path);
      ADD_FAILURE() << "no error for " << what;
    } catch (const std::runtime_error& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(path), std::string::npos) << m;
      EXPECT_NE(m.find(what), std::string::npos) << m;
    }
  }

  fs::path dir_;
};

TEST_F(ResultsJson, RoundTripKeepsNaNAndInfinities) {
  const Results r = sample();
  write_results(r, dir_.string());
  const std::string path = (dir_ / "results.json").string();
  const Results back = read_results(path);

  // The non-finite values, one by one (the text comparison below cannot tell a rule that
  // loses them the same way twice).
  ASSERT_EQ(back.groups.size(), 1u);
  const GroupResult& g = back.groups[0];
  EXPECT_TRUE(std::isinf(g.contacts_per_100m) && g.contacts_per_100m > 0);
  EXPECT_TRUE(std::isinf(g.blocked_fraction) && g.blocked_fraction < 0);
  EXPECT_TRUE(std::isnan(g.front_mse));
  ASSERT_EQ(g.per_cell_mse.size(), 3u);
  EXPECT_TRUE(std::isnan(g.per_cell_mse[1]));
  ASSERT_EQ(back.episodes.size(), 1u);
  const EpisodeMetrics& m = back.episodes[0].metrics;
  EXPECT_TRUE(std::isnan(m.mse));
  EXPECT_TRUE(std::isinf(m.contacts_per_100m) && m.contacts_per_100m > 0);
  ASSERT_EQ(m.per_cell_mse.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_TRUE(same(m.per_cell_mse[k], r.episodes[0].metrics.per_cell_mse[k])) << k;
  }
  ASSERT_EQ(back.training.size(), 1u);
  EXPECT_TRUE(std::isinf(back.training[0].first10_loss));
  EXPECT_TRUE(std::isnan(back.training[0].last10_loss));
  ASSERT_EQ(back.targets.size(), 2u);
  EXPECT_TRUE(std::isinf(back.targets[0].measured));
  EXPECT_TRUE(std::isnan(back.targets[1].measured));
  EXPECT_FALSE(back.targets[1].evaluated);

  // Some of the rest by hand, then all of it: written again, the file is the same to the byte.
  EXPECT_EQ(back.protocol, "smoke");
  EXPECT_EQ(back.runs_used, 3);
  ASSERT_EQ(back.skipped.size(), 1u);
  EXPECT_EQ(back.skipped[0].error, "bcnav-sim exited 1");
  EXPECT_EQ(back.episodes[0].run_id, r.episodes[0].run_id);
  EXPECT_EQ(back.episodes[0].seed, 7u);
  EXPECT_EQ(m.front, r.episodes[0].metrics.front);
  EXPECT_EQ(m.coverage.visited, 3);
  EXPECT_EQ(m.coverage.reachable, 120);
  EXPECT_DOUBLE_EQ(m.coverage.fraction, 0.025);
  EXPECT_FALSE(m.collision_free);
  EXPECT_EQ(back.episodes[0].damage, r.episodes[0].damage);
  EXPECT_DOUBLE_EQ(g.baseline_mean_mse, 1.0 / 3.0);
  // The fields added later, both structs.
  EXPECT_DOUBLE_EQ(g.cell0_mse, 0.03125);
  EXPECT_EQ(g.blocked_ahead_rule, "clearance");
  EXPECT_EQ(g.blocked_ahead.frames, 40);
  EXPECT_EQ(g.blocked_ahead.right, 30);
  EXPECT_EQ(g.blocked_ahead.truly_blocked, 8);
  EXPECT_EQ(g.blocked_ahead.false_open, 6);
  EXPECT_EQ(g.blocked_ahead.false_blocked, 4);
  EXPECT_DOUBLE_EQ(g.blocked_ahead_rates.false_open, 0.75);
  EXPECT_TRUE(std::isnan(g.blocked_ahead_rates.false_blocked));
  EXPECT_EQ(g.laser_episodes, 2);
  EXPECT_DOUBLE_EQ(g.coverage_vs_laser, 0.5);
  EXPECT_TRUE(std::isnan(g.laser_blocked_fraction));
  EXPECT_DOUBLE_EQ(g.blocked_vs_laser, -0.25);
  EXPECT_DOUBLE_EQ(m.cell0_mse, 0.5);
  EXPECT_EQ(m.blocked_ahead_rule, "paper");
  EXPECT_EQ(m.blocked_ahead.false_blocked, 1);
  EXPECT_DOUBLE_EQ(m.blocked_ahead_rates.false_blocked, 1.0 / 16);
  EXPECT_EQ(back.variants.at(0).world, "all");
  EXPECT_EQ(back.training[0].samples, 1ULL << 40);
  EXPECT_EQ(back.claims.at(0).verdict, "not reproduced");
  EXPECT_EQ(back.notes, r.notes);
  const std::string first = slurp(path);
  const fs::path again = dir_ / "again";
  fs::create_directories(again);
  write_results(back, again.string());
  EXPECT_EQ(slurp(again / "results.json"), first);

  // The layout the other readers of results.json rely on.
  const json j = json::parse(first);
  EXPECT_EQ(j["groups"][0]["contacts_per_100m"], "inf");
  EXPECT_EQ(j["groups"][0]["blocked_fraction"], "-inf");
  EXPECT_TRUE(j["groups"][0]["front_mse"].is_null());
  EXPECT_EQ(j["episodes"][0]["run"], r.episodes[0].run_id);
  EXPECT_EQ(j["episodes"][0]["coverage_cells"], 3);
  EXPECT_TRUE(j["targets"][1]["measured"].is_null());
  EXPECT_EQ(j["skipped"][0]["status"], "failed");
}

TEST_F(ResultsJson, NullContactsPer100mOfAnOlderFileIsInfinity) {
  // Before "inf", every non-finite number was written as null.
  const std::string path = write_edited([](json& j) {
    j["variants"][0]["contacts_per_100m"] = nullptr;
    j["episodes"][0]["contacts_per_100m"] = nullptr;
    j["variants"][0]["mse"] = nullptr;
  });
  const Results back = read_results(path);
  EXPECT_TRUE(std::isinf(back.variants[0].contacts_per_100m) &&
              back.variants[0].contacts_per_100m > 0);
  EXPECT_TRUE(std::isinf(back.episodes[0].metrics.contacts_per_100m));
  EXPECT_TRUE(std::isnan(back.variants[0].mse));
}

TEST_F(ResultsJson, OlderFileWithoutTheNavigationFieldsReadsThemAsAbsent) {
  // A results.json written before cell 0, blocked-ahead and against-the-laser measures.
  const std::string path = write_edited([](json& j) {
    for (const char* list : {"groups", "variants", "episodes"}) {
      for (json& o : j[list]) {
        for (auto it = o.begin(); it != o.end();) {
          const std::string k = it.key();
          const bool added = k == "cell0_mse" || k.rfind("blocked_ahead", 0) == 0 ||
                             k.find("laser") != std::string::npos;
          it = added ? o.erase(it) : std::next(it);
        }
      }
    }
  });
  ASSERT_EQ(slurp(path).find("cell0_mse"), std::string::npos);
  ASSERT_EQ(slurp(path).find("blocked_ahead"), std::string::npos);
  const Results back = read_results(path);
  const GroupResult& g = back.variants.at(0);
  EXPECT_TRUE(std::isnan(g.cell0_mse));
  EXPECT_EQ(g.blocked_ahead_rule, "");
  EXPECT_EQ(g.blocked_ahead.frames, 0);
  EXPECT_TRUE(std::isnan(g.blocked_ahead_rates.right));
  EXPECT_TRUE(std::isnan(g.blocked_ahead_rates.false_open));
  EXPECT_EQ(g.laser_episodes, 0);
  EXPECT_TRUE(std::isnan(g.coverage_vs_laser));
  EXPECT_TRUE(std::isnan(g.blocked_vs_laser));
  const EpisodeMetrics& m = back.episodes.at(0).metrics;
  EXPECT_TRUE(std::isnan(m.cell0_mse));
  EXPECT_EQ(m.blocked_ahead.right, 0);
  // The fields that were always there still read.
  EXPECT_DOUBLE_EQ(g.coverage, 0.0625);
  EXPECT_DOUBLE_EQ(back.groups.at(0).mse, 0.125);
}

TEST_F(ResultsJson, MalformedFileNamesTheFileAndWhatIsWrong) {
  expect_refused((dir_ / "missing.json").string(), "cannot open");
  const std::string not_json = (dir_ / "not_json.json").string();
  std::ofstream(not_json) << "{ \"groups\": [";
  expect_refused(not_json, "parse error");
  expect_refused(write_edited([](json& j) { j.erase("protocol"); }), "protocol: missing");
  expect_refused(write_edited([](json& j) { j["groups"][0].erase("mse"); }),
                 "groups[0].mse: missing");
  expect_refused(write_edited([](json& j) { j["groups"][0]["mse"] = "much"; }),
                 "groups[0].mse: expected a number");
  // A field added later may be absent, but not wrong.
  expect_refused(write_edited([](json& j) { j["variants"][0]["coverage_vs_laser"] = "most"; }),
                 "variants[0].coverage_vs_laser: expected a number");
  expect_refused(write_edited([](json& j) { j["episodes"][0]["blocked_ahead_frames"] = "many"; }),
                 "episodes[0].blocked_ahead_frames: ");
  // null is a double's NaN, never an integer's value.
  expect_refused(write_edited([](json& j) { j["variants"][0]["contacts"] = nullptr; }),
                 "variants[0].contacts: [json.exception.type_error");
  expect_refused(write_edited([](json& j) { j["episodes"][0]["per_cell_mse"] = 0.5; }),
                 "episodes[0].per_cell_mse: expected an array");
  expect_refused(write_edited([](json& j) { j["training"][0] = "cycle 1"; }),
                 "training[0]: expected an object");
  expect_refused(write_edited([](json& j) { j["skipped"][0].erase("id"); }), "skipped[0]: ");
}

}  // namespace
}  // namespace bcnav::tools::analysis
