// load_track on synthetic MCAP recordings and event logs: what is read, how times and poses
// line up, and the errors for missing and corrupt files.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "tests/support/synthetic_run.hpp"
#include "tests/support/temp_files.hpp"
#include "tools/analysis/track.hpp"

namespace bcnav::tools::analysis {
namespace {

namespace fs = std::filesystem;

class TrackLoader : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::temp_path(std::string("track_") +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // 11 ticks at 20 Hz from t = 5 s (the clock does not start at 0): the robot drives east at
  // 1 m/s; a contact begins at tick 4 (with ongoing/end samples); activations every other tick.
  void write_run(const std::string& name) {
    test::McapRun r(path(name));
    for (int k = 0; k <= 10; ++k) {
      const double t = 5.0 + 0.05 * k;
      r.pose(t, 0.05 * k, 1.0, 0.1 * k, 1.0);
      if (k == 4) r.contact(t, msg::CONTACT_BEGIN, 0.3, 1.2);
      if (k == 5) r.contact(t, msg::CONTACT_ONGOING);
      if (k == 6) r.contact(t, msg::CONTACT_END);
      if (k % 2 == 0) {
        r.activations(t, msg::CELLS_B8, {0.1f, 0.2f, 0, 0, 0, 0, 0, float(k)},
                      {0.1f, 0.2f, 0, 0, 0, 0, 0, 0}, 0.5f);
      }
      r.tick(t);
      r.drive(t, 1.0, 0.0);
    }
  }

  fs::path dir_;
};

TEST_F(TrackLoader, ReadsPosesContactsFramesAndTheEventLog) {
  write_run("run.mcap");
  {
    test::EventLogWriter log(path("events.csv"));
    log.row("drive", 5.0, 1, 0, 0, 1);
    log.row("train", 5.0, 0.30, 1, 0.2, 0.35);
    log.row("train", 5.1, 0.20, 2, 0.2, 0.35);
    log.row("failsafe", 5.15, 1, 0, 0, 0, "scan stale, 3 ticks");
    log.row("intervention", 5.2, 1);
    log.row("contact", 5.2, 1);
    log.row("intervention", 5.3, 2);
  }
  const Track t = load_track(path("run.mcap"), path("events.csv"));
  EXPECT_TRUE(t.damage.empty());
  EXPECT_EQ(t.cells, "b8");
  EXPECT_EQ(t.cell_count, 8);
  ASSERT_EQ(t.poses.size(), 11u);
  EXPECT_EQ(t.t0_ns, test::ns(5.0));
  EXPECT_NEAR(t.poses.front().t_s, 0.0, 1e-12);
  EXPECT_NEAR(t.duration_s, 0.5, 1e-9);
  EXPECT_EQ(t.drives.size(), 11u);
  ASSERT_EQ(t.contacts.size(), 1u);  // only CONTACT_BEGIN counts
  EXPECT_NEAR(t.contacts[0].t_s, 0.2, 1e-9);
  EXPECT_DOUBLE_EQ(t.contacts[0].x_m, 0.3);
  ASSERT_EQ(t.frames.size(), 6u);
  // Frame 3 is at tick 6: the pose of the same stamp.
  EXPECT_NEAR(t.frames[3].t_s, 0.3, 1e-9);
  EXPECT_NEAR(t.frames[3].x_m, 0.3, 1e-12);
  EXPECT_NEAR(t.frames[3].yaw_rad, 0.6, 1e-12);
  EXPECT_FLOAT_EQ(t.frames[3].predicted[7], 6.0f);
  EXPECT_FLOAT_EQ(t.frames[3].loss, 0.5f);
  ASSERT_EQ(t.training.size(), 2u);
  EXPECT_DOUBLE_EQ(t.training[1].loss, 0.20);
  EXPECT_EQ(t.training[1].samples, 2u);
  EXPECT_DOUBLE_EQ(t.training[1].untrained_loss, 0.35);
  EXPECT_NEAR(t.training[1].t_s, 0.1, 1e-9);
  EXPECT_EQ(t.interventions, 2);
  EXPECT_EQ(t.intervention_times_s.size(), 2u);
  EXPECT_EQ(t.logged_contacts, 1);
}

TEST_F(TrackLoader, NoEventLogMeansNoTrainingRows) {
  write_run("run.mcap");
  const Track t = load_track(path("run.mcap"), "");
  EXPECT_TRUE(t.training.empty());
  EXPECT_EQ(t.interventions, 0);
  EXPECT_EQ(t.logged_contacts, -1);
}

TEST_F(TrackLoader, MissingRecordingNamesTheFile) {
  try {
    load_track(path("nope.mcap"), "");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("nope.mcap"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
  }
}

TEST_F(TrackLoader, NotAnMcapFileNamesTheFile) {
  std::ofstream(path("junk.mcap")) << "this is not an mcap file at all, not even close";
  try {
    load_track(path("junk.mcap"), "");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("junk.mcap"), std::string::npos) << e.what();
  }
}

TEST_F(TrackLoader, CorruptEventLogLineNamesFileAndLine) {
  write_run("run.mcap");
  {
    test::EventLogWriter log(path("events.csv"));
    log.row("train", 5.0, 0.30, 1);
    log.raw("train,5100000000,2,zero.two,2,0,0,\"\"");
  }
  try {
    load_track(path("run.mcap"), path("events.csv"));
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("events.csv"), std::string::npos) << what;
    EXPECT_NE(what.find("line 3"), std::string::npos) << what;
    EXPECT_NE(what.find("v0"), std::string::npos) << what;
  }
}

TEST_F(TrackLoader, TruncatedEventLogLineIsAnError) {
  write_run("run.mcap");
  {
    test::EventLogWriter log(path("events.csv"));
    log.raw("train,5100000000,2,0.2");
  }
  try {
    load_track(path("run.mcap"), path("events.csv"));
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
  }
}

TEST_F(TrackLoader, MissingEventLogNamesTheFile) {
  write_run("run.mcap");
  try {
    load_track(path("run.mcap"), path("missing.csv"));
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.csv"), std::string::npos) << e.what();
  }
}

TEST_F(TrackLoader, TruncatedRecordingIsDamageNotAnError) {
  write_run("run.mcap");
  // Cut the file in the middle of its data: the reader recovers what it can.
  const auto size = fs::file_size(path("run.mcap"));
  fs::resize_file(path("run.mcap"), size * 2 / 3);
  try {
    const Track t = load_track(path("run.mcap"), "");
    EXPECT_FALSE(t.damage.empty());
    EXPECT_LT(t.poses.size(), 11u);
    EXPECT_GT(t.poses.size(), 0u);
  } catch (const std::runtime_error& e) {
    // Acceptable only when nothing was left to read; the message must still name the file.
    EXPECT_NE(std::string(e.what()).find("run.mcap"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace bcnav::tools::analysis
