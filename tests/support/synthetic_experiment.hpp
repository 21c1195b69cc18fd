// An experiment folder made in a test, laid out as bcnav-experiment leaves one: the room world
// (room.yaml), the manifest and its runs, each run's files in a folder named by its id. The one
// fixture of the tests that read such a folder - the results (tests/unit/analysis) and
// bcnav-report (tests/unit/report) - which write the runs' recordings and event logs with
// synthetic_run.hpp.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/synthetic_run.hpp"
#include "tests/support/temp_files.hpp"
#include "tools/analysis/manifest.hpp"

namespace bcnav::test {

// An empty folder of the running test's own, "<what>_<test name>" in the test process's folder
// (kept when a test fails).
inline std::filesystem::path fresh_test_dir(const std::string& what) {
  const std::filesystem::path dir =
      temp_path(what + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

class SyntheticExperiment : public ::testing::Test {
 protected:
  // A fresh folder (fresh_test_dir(what)) holding room.yaml, room_yaml() named `world`; the
  // manifest of a smoke protocol with seed 1 whose one test world is the room.
  SyntheticExperiment(const std::string& what, const std::string& world)
      : dir_(fresh_test_dir(what)), world_(world) {
    std::ofstream(dir_ / "room.yaml") << room_yaml(/*partition=*/false, world_);
    m_.protocol = "smoke";
    m_.seeds = {1};
    m_.test_worlds = {"room.yaml"};
  }

  // A run's entry, as bcnav-experiment writes it, appended to the manifest: seed 1, in the
  // room (its path relative to the folder); its folder is its id, its recording and event log
  // are in it. The baselines (laser, blind) drive with their own policy on b8 cells, the cell
  // variants with the clearance policy. The reference lasts until the next add_run.
  tools::analysis::RunEntry& add_run(const std::string& id, const std::string& variant,
                                     const std::string& phase, int cycle,
                                     const std::string& status = "done") {
    const bool baseline = variant == "laser" || variant == "blind";
    tools::analysis::RunEntry r;
    r.id = id;
    r.variant = variant;
    r.cells = baseline ? "b8" : variant;
    r.policy = baseline ? variant : "clearance";
    r.seed = 1;
    r.phase = phase;
    r.cycle = cycle;
    r.world = world_;
    r.world_path = "room.yaml";
    r.dir = id;
    r.recording = id + "/run.mcap";
    r.event_log = id + "/events.csv";
    r.status = status;
    m_.runs.push_back(r);
    return m_.runs.back();
  }

  // Where a run's recording and event log go (absolute paths); their folder is made.
  std::string recording_path(const tools::analysis::RunEntry& r) const {
    std::filesystem::create_directories(dir_ / r.dir);
    return (dir_ / r.recording).string();
  }
  std::string event_log_path(const tools::analysis::RunEntry& r) const {
    std::filesystem::create_directories(dir_ / r.dir);
    return (dir_ / r.event_log).string();
  }

  // experiment.json, from m_ as it stands.
  void write_manifest() const {
    tools::analysis::write_manifest(m_, (dir_ / "experiment.json").string());
  }

  std::filesystem::path dir_;
  tools::analysis::Manifest m_;

 private:
  std::string world_;
};

}  // namespace bcnav::test
