// INPUTs: experiment folders give the recordings of their finished runs of the chosen phases
// with the manifest's worlds; files given directly are named by --world-of or their file name.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/support/temp_files.hpp"
#include "tools/analysis/manifest.hpp"
#include "tools/train/input_error.hpp"
#include "tools/train/inputs.hpp"

namespace bcnav::tools::train {
namespace {

namespace fs = std::filesystem;

analysis::RunEntry run(const std::string& id, const std::string& phase, const std::string& world,
                       const std::string& variant, const std::string& status) {
  analysis::RunEntry r;
  r.id = id;
  r.phase = phase;
  r.world = world;
  r.variant = variant;
  r.status = status;
  r.recording = id + "/run.mcap";
  return r;
}

std::string make_experiment() {
  const std::string dir = test::temp_path("inputs_experiment");
  fs::create_directories(dir);
  analysis::Manifest m;
  m.runs = {run("b8/train/c1-w1", "train", "w1", "b8", "done"),
            run("b8/train/c1-w2", "train", "w2", "b8", "done"),
            run("b8/train/c2-w1", "train", "w1", "b8", "pending"),
            run("b8/test/t1-e0", "test", "t1", "b8", "done"),
            run("laser/test/t1-e0", "test", "t1", "laser", "done")};
  analysis::write_manifest(m, dir + "/experiment.json");
  return dir;
}

TEST(Inputs, AnExperimentFolderGivesItsFinishedTrainingRuns) {
  const std::string dir = make_experiment();
  std::vector<std::string> notes;
  const auto in = resolve_inputs({dir}, InputOptions{}, notes);
  ASSERT_EQ(in.size(), 2u);
  EXPECT_EQ(in[0].world, "w1");
  EXPECT_EQ(in[1].world, "w2");
  EXPECT_EQ(in[0].path, (fs::path(dir) / "b8/train/c1-w1/run.mcap").string());
  EXPECT_EQ(in[0].phase, "train");
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("pending"), std::string::npos) << notes[0];
}

TEST(Inputs, PhasesAndVariantsChooseTheRuns) {
  const std::string dir = make_experiment();
  std::vector<std::string> notes;
  InputOptions o;
  o.phases = {"test"};
  EXPECT_EQ(resolve_inputs({dir}, o, notes).size(), 2u);
  o.variants = {"b8"};
  const auto b8 = resolve_inputs({dir}, o, notes);
  ASSERT_EQ(b8.size(), 1u);
  EXPECT_EQ(b8[0].run, "b8/test/t1-e0");
  o.phases = {"train", "test"};
  EXPECT_EQ(resolve_inputs({dir}, o, notes).size(), 3u);
  o.phases = {"tests"};
  EXPECT_THROW(resolve_inputs({dir}, o, notes), InputError);
  o.phases = {"test"};
  o.variants = {"b24"};
  EXPECT_THROW(resolve_inputs({dir}, o, notes), InputError) << "nothing selected";
}

TEST(Inputs, FilesAreNamedByWorldOfOrTheirFileName) {
  const std::string dir = test::temp_path("inputs_files");
  fs::create_directories(dir);
  const std::string a = dir + "/corridor_day.mcap", b = dir + "/b.mcap";
  std::ofstream(a) << "x";
  std::ofstream(b) << "x";
  std::vector<std::string> notes;
  InputOptions o;
  o.world_of = {parse_world_of(b + "=maze")};
  const auto in = resolve_inputs({a, b}, o, notes);
  ASSERT_EQ(in.size(), 2u);
  EXPECT_EQ(in[0].world, "corridor_day");
  EXPECT_EQ(in[1].world, "maze");
  o.world_of = {parse_world_of(dir + "/c.mcap=x")};
  EXPECT_THROW(resolve_inputs({a}, o, notes), InputError) << "--world-of for no input";
  EXPECT_THROW(parse_world_of("no_equals"), InputError);
  EXPECT_THROW(parse_world_of("file="), InputError);
}

TEST(Inputs, RefusesMissingPathsAndFoldersWithoutAManifest) {
  std::vector<std::string> notes;
  const std::string missing = test::temp_path("inputs_missing.mcap");
  try {
    resolve_inputs({missing}, InputOptions{}, notes);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos);
  }
  const std::string empty = test::temp_path("inputs_empty_dir");
  fs::create_directories(empty);
  EXPECT_THROW(resolve_inputs({empty}, InputOptions{}, notes), InputError);
  const std::string bad = test::temp_path("inputs_bad_manifest");
  fs::create_directories(bad);
  std::ofstream(bad + "/experiment.json") << "{ not json";
  EXPECT_THROW(resolve_inputs({bad}, InputOptions{}, notes), InputError);
  EXPECT_THROW(resolve_inputs({}, InputOptions{}, notes), InputError);
}

}  // namespace
}  // namespace bcnav::tools::train
