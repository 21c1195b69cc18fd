// --generated-train-worlds / --add-generated-train-worlds: the worlds are written before the
// plan, and the plan trains on the files - instead of the paper's five or after them.
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <map>
#include <random>
#include <set>
#include <string>

#include "sim_backend/world/world_loader.hpp"
#include "tools/experiment/generated_worlds.hpp"
#include "tools/experiment/protocol.hpp"

namespace ex = bcnav::tools::experiment;
namespace fs = std::filesystem;

namespace {

class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = fs::temp_directory_path() / ("bcnav_gen_worlds_" + std::to_string(rd()));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string str() const { return path_.string(); }

 private:
  fs::path path_;
};

// Spawn poses per world, each world loaded once (a load makes its textures).
int spawns(const std::string& world) {
  static std::map<std::string, int> known;
  const auto it = known.find(world);
  if (it != known.end()) return it->second;
  return known[world] = static_cast<int>(bcnav::sim::load_world(world).spawns.size());
}

ex::Config smoke(const std::string& dir, int count, const std::string& mode) {
  ex::Config c;
  c.protocol = "custom";
  c.times = ex::protocol_times("smoke");
  c.baselines = false;
  c.generated.count = count;
  c.generated.seed = 7;
  c.generated.mode = mode;
  c.generated.dir = dir + "/worlds";
  return c;
}

}  // namespace

TEST(ExperimentGeneratedWorlds, ReplaceTrainsOnTheGeneratedFilesOnly) {
  TempDir dir;
  ex::Config c = smoke(dir.str(), 2, "replace");
  const auto lines = ex::generate_train_worlds(c);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].rfind("gen_7_0", 0), 0u) << lines[0];
  const std::vector<std::string> files = {dir.str() + "/worlds/gen_7_0.yaml",
                                          dir.str() + "/worlds/gen_7_1.yaml"};
  EXPECT_EQ(c.generated.files, files);
  EXPECT_EQ(c.train_worlds, files);
  for (const auto& f : files) EXPECT_TRUE(fs::is_regular_file(f)) << f;

  const auto runs = ex::plan_runs(c, spawns);
  ASSERT_EQ(runs.size(), 3u * 2u + 3u);  // three cycles over the two worlds, then the tests
  for (int i = 0; i < 6; ++i) {
    const auto& e = runs[static_cast<std::size_t>(i)].entry;
    EXPECT_EQ(e.phase, "train");
    EXPECT_EQ(e.world_path, files[static_cast<std::size_t>(i % 2)]);
    EXPECT_EQ(e.world, "gen_7_" + std::to_string(i % 2));
    EXPECT_EQ(e.spawn, (e.cycle - 1) % spawns(files[static_cast<std::size_t>(i % 2)]));
  }
  EXPECT_EQ(runs[6].entry.phase, "test");
  EXPECT_EQ(runs[6].entry.world, ex::default_test_worlds()[0]);
}

TEST(ExperimentGeneratedWorlds, AddTrainsOnThePapersFiveThenTheGenerated) {
  TempDir dir;
  ex::Config c = smoke(dir.str(), 3, "add");
  ex::generate_train_worlds(c);
  ASSERT_EQ(c.train_worlds.size(), 8u);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(c.train_worlds[i], ex::default_train_worlds()[i]);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(c.train_worlds[5 + i], dir.str() + "/worlds/gen_7_" + std::to_string(i) + ".yaml");
  }
  const auto runs = ex::plan_runs(c, spawns);
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(runs[i].entry.cycle, 1);
    EXPECT_EQ(runs[i].entry.world,
              i < 5 ? ex::default_train_worlds()[i] : "gen_7_" + std::to_string(i - 5));
  }
  EXPECT_EQ(runs[8].entry.cycle, 2);
  EXPECT_EQ(runs[8].entry.world, ex::default_train_worlds()[0]);
}

TEST(ExperimentGeneratedWorlds, GeneratedWorldsAvoidTheTestWorldsColours) {
  TempDir dir;
  ex::Config c = smoke(dir.str(), 2, "replace");
  ex::generate_train_worlds(c);
  std::set<std::array<int, 3>> test_colors;
  for (const auto& t : c.test_worlds) {
    for (const auto& tex : bcnav::sim::load_world(t).textures)
      for (const cv::Vec3b& col : tex.spec().colors) test_colors.insert({col[0], col[1], col[2]});
  }
  ASSERT_FALSE(test_colors.empty());
  for (const auto& f : c.generated.files) {
    for (const auto& tex : bcnav::sim::load_world(f).textures)
      for (const cv::Vec3b& col : tex.spec().colors)
        EXPECT_FALSE(test_colors.count({col[0], col[1], col[2]})) << f;
  }
}

TEST(ExperimentGeneratedWorlds, BadModeOrCountIsRefused) {
  TempDir dir;
  ex::Config c = smoke(dir.str(), 1, "instead");
  EXPECT_THROW(ex::generate_train_worlds(c), std::invalid_argument);
  c = smoke(dir.str(), 0, "add");
  EXPECT_THROW(ex::generate_train_worlds(c), std::invalid_argument);
  EXPECT_EQ(c.train_worlds, ex::default_train_worlds()) << "left as it was";
}
