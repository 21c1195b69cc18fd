// Samples from a recording: the labels are compute_labels on the same tick's scan and pose (or
// the newest before the frame), frames are thinned by --frame-rate and area-averaged to the
// input size, and bad recordings are refused with the file and what is wrong.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "firmware_like/cells/labels.hpp"
#include "tests/support/synthetic_run.hpp"
#include "tests/support/temp_files.hpp"
#include "tests/unit/train/synthetic_recording.hpp"
#include "tools/train/input_error.hpp"
#include "tools/train/recording_samples.hpp"

namespace bcnav::tools::train {
namespace {

namespace fs = std::filesystem;
using bcnav::test::McapRun;
using test::constant_image;
using test::sweeping_ranges;

std::string path_for(const std::string& name) {
  const std::string dir = bcnav::test::temp_path("recording_samples");
  fs::create_directories(dir);
  return dir + "/" + name;
}

std::vector<float> expected_labels(const fw::cells::LabelConfig& config,
                                   const std::vector<float>& ranges, double x, double y,
                                   double yaw) {
  std::vector<float> out(static_cast<std::size_t>(fw::cells::cell_count(config.kind)));
  const fw::cells::ScanView view{
      ranges, 0.0f, static_cast<float>(2.0 * std::numbers::pi / static_cast<double>(ranges.size())),
      10.0f};
  EXPECT_TRUE(fw::cells::compute_labels(config, view, x, y, yaw, out));
  return out;
}

double pose_x(int k) {
  return 1.0 + 0.01 * k;
}
double pose_yaw(int k) {
  return 0.05 * k;
}

// Lockstep at 20 Hz for `seconds`: scan and pose every tick, a camera frame every other tick
// (10 Hz) whose grey level is the tick number.
void write_lockstep(const std::string& path, double seconds, int side = 16) {
  McapRun r(path, mcap::Compression::kZstd);
  const int ticks = static_cast<int>(std::lround(seconds * 20));
  for (int k = 0; k < ticks; ++k) {
    const double t = 0.05 * k;
    r.scan(t, sweeping_ranges(k));
    r.pose(t, pose_x(k), 2.0, pose_yaw(k));
    if (k % 2 == 0) r.camera(t, side, side, constant_image(side, std::uint8_t(k), 0, 0));
    r.tick(t);
  }
}

TEST(RecordingSamples, LabelsAreComputeLabelsOfTheSameTick) {
  const std::string path = path_for("lockstep.mcap");
  write_lockstep(path, 2.0);
  for (const auto kind :
       {fw::cells::CellKind::kB8, fw::cells::CellKind::kB24, fw::cells::CellKind::kHd12}) {
    SampleOptions options;
    options.labels.kind = kind;
    options.labels.sampling = fw::cells::RangeSampling::kSectorMin;
    SampleSet set(16, fw::cells::cell_count(kind));
    const RecordingStats s = add_recording_samples(path, "room", options, set);
    ASSERT_EQ(s.camera_frames, 20);
    ASSERT_EQ(s.samples, 20);
    EXPECT_FALSE(s.resized);
    ASSERT_EQ(set.size(), 20u);
    for (std::size_t i = 0; i < set.size(); ++i) {
      const int k = static_cast<int>(2 * i);  // the frame's tick
      EXPECT_EQ(set.frame(i)[0], k) << "frames in time order";
      EXPECT_NEAR(set.t_s(i), 0.05 * k, 1e-9);
      const std::vector<float> want =
          expected_labels(options.labels, sweeping_ranges(k), pose_x(k), 2.0, pose_yaw(k));
      for (std::size_t c = 0; c < want.size(); ++c) {
        ASSERT_EQ(set.labels(i)[c], want[c]) << "sample " << i << " cell " << c;
      }
    }
    EXPECT_EQ(set.worlds(), std::vector<std::string>{"room"});
  }
}

TEST(RecordingSamples, UsesTheNewestScanAndPoseAtOrBeforeTheFrame) {
  // Real-time style: frames 20 ms after a scan and 30 ms before the next one.
  const std::string path = path_for("realtime.mcap");
  {
    McapRun r(path, mcap::Compression::kZstd);
    for (int k = 0; k < 10; ++k) {
      r.scan(0.05 * k, sweeping_ranges(k));
      r.pose(0.05 * k, pose_x(k), 2.0, pose_yaw(k));
    }
    r.camera(0.0, 16, 16, constant_image(16, 1, 1, 1));   // same stamp as scan 0: uses it
    r.camera(0.12, 16, 16, constant_image(16, 2, 2, 2));  // scans at 0.10 and 0.15: 0.10
    r.camera(0.47, 16, 16, constant_image(16, 3, 3, 3));  // 0.45
  }
  SampleOptions options;
  SampleSet set(16, 8);
  const RecordingStats s = add_recording_samples(path, "w", options, set);
  ASSERT_EQ(s.samples, 3);
  const int ticks[3] = {0, 2, 9};
  for (std::size_t i = 0; i < 3; ++i) {
    const int k = ticks[i];
    const auto want =
        expected_labels(options.labels, sweeping_ranges(k), pose_x(k), 2.0, pose_yaw(k));
    for (std::size_t c = 0; c < 8; ++c) ASSERT_EQ(set.labels(i)[c], want[c]) << i << " " << c;
  }
}

TEST(RecordingSamples, FramesWithoutInputsOrWithStaleOnesAreLeftOutAndCounted) {
  const std::string path = path_for("gaps.mcap");
  {
    McapRun r(path, mcap::Compression::kZstd);
    r.camera(0.0, 16, 16, constant_image(16, 1, 1, 1));  // before any scan
    for (int k = 1; k <= 4; ++k) {
      r.scan(0.05 * k, sweeping_ranges(k));
      r.pose(0.05 * k, 1.0, 1.0, 0.0);
    }
    r.camera(0.2, 16, 16, constant_image(16, 2, 2, 2));  // fine
    r.camera(0.5, 16, 16, constant_image(16, 3, 3, 3));  // newest scan 0.3 s old: stale
    r.scan(0.6, std::vector<float>(24, -1.0f));          // malformed
    r.pose(0.6, 1.0, 1.0, 0.0);
    r.camera(0.6, 16, 16, constant_image(16, 4, 4, 4));
  }
  SampleSet set(16, 8);
  const RecordingStats s = add_recording_samples(path, "w", SampleOptions{}, set);
  EXPECT_EQ(s.camera_frames, 4);
  EXPECT_EQ(s.samples, 1);
  EXPECT_EQ(s.skipped_no_input, 1);
  EXPECT_EQ(s.skipped_stale, 1);
  EXPECT_EQ(s.skipped_invalid_label, 1);
  ASSERT_EQ(set.size(), 1u);
  EXPECT_EQ(set.frame(0)[0], 2);
}

TEST(RecordingSamples, FrameRateKeepsAtMostThatManyFramesPerSimulatedSecond) {
  const std::string path = path_for("rate.mcap");
  write_lockstep(path, 3.0);  // 30 frames at 10 Hz
  SampleOptions options;
  options.frame_rate_hz = 2.0;
  SampleSet set(16, 8);
  const RecordingStats s = add_recording_samples(path, "w", options, set);
  EXPECT_EQ(s.camera_frames, 30);
  EXPECT_EQ(s.samples, 6);  // 0, 0.5, ..., 2.5
  EXPECT_EQ(s.skipped_rate, 24);
  for (std::size_t i = 1; i < set.size(); ++i) {
    EXPECT_GE(set.t_s(i) - set.t_s(i - 1), 0.5 - 1e-9);
  }
  for (int second = 0; second < 3; ++second) {
    int n = 0;
    for (std::size_t i = 0; i < set.size(); ++i)
      n += set.t_s(i) >= second && set.t_s(i) < second + 1;
    EXPECT_LE(n, 2) << "second " << second;
  }
  options.frame_rate_hz = 3.0;  // not a divisor of 10 Hz: frames 0.4 s apart
  SampleSet set3(16, 8);
  EXPECT_EQ(add_recording_samples(path, "w", options, set3).samples, 8);
}

TEST(RecordingSamples, LargerFramesAreAreaAveragedToTheInput) {
  const std::string path = path_for("large.mcap");
  write_lockstep(path, 0.5, 64);  // 64 x 64 frames, input 16
  SampleSet set(16, 8);
  const RecordingStats s = add_recording_samples(path, "w", SampleOptions{}, set);
  EXPECT_TRUE(s.resized);
  EXPECT_EQ(s.source_width, 64);
  ASSERT_EQ(set.size(), 5u);
  for (std::size_t i = 0; i < set.size(); ++i) {
    const auto f = set.frame(i);
    ASSERT_EQ(f.size(), 16u * 16u * 3u);
    for (std::size_t p = 0; p < f.size(); p += 3) {
      ASSERT_EQ(f[p], 2 * i);
      ASSERT_EQ(f[p + 1], 0);
    }
  }
}

TEST(RecordingSamples, ChecksItsLabelsAgainstTheControllersRecordedTargets) {
  const std::string path = path_for("targets.mcap");
  fw::cells::LabelConfig config;
  {
    McapRun r(path, mcap::Compression::kZstd);
    for (int k = 0; k < 4; ++k) {
      const double t = 0.05 * k;
      r.scan(t, sweeping_ranges(k));
      r.pose(t, pose_x(k), 2.0, pose_yaw(k));
      r.camera(t, 16, 16, constant_image(16, 9, 9, 9));
      std::vector<float> target =
          expected_labels(config, sweeping_ranges(k), pose_x(k), 2.0, pose_yaw(k));
      if (k == 3) target[5] += 0.1f;  // one frame the controller labelled otherwise
      r.activations(t, msg::CELLS_B8, std::vector<float>(target.size()), target, 0);
    }
  }
  SampleSet set(16, 8);
  const RecordingStats s = add_recording_samples(path, "w", SampleOptions{}, set);
  EXPECT_EQ(s.recorded_targets_compared, 4);
  EXPECT_EQ(s.recorded_targets_differing, 1);
}

std::string error_of(const std::string& path, int side = 16, SampleOptions options = {}) {
  SampleSet set(side, 8);
  try {
    add_recording_samples(path, "w", options, set);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RecordingSamples, RefusesMissingAndNonMcapFiles) {
  const std::string missing = path_for("missing.mcap");
  EXPECT_NE(error_of(missing).find(missing), std::string::npos);
  const std::string text = path_for("text.mcap");
  std::ofstream(text) << "not a recording\n";
  const std::string e = error_of(text);
  EXPECT_NE(e.find(text), std::string::npos) << e;
}

TEST(RecordingSamples, RefusesADamagedFileNamingTheOffsetUnlessAllowed) {
  const std::string path = path_for("damaged.mcap");
  {
    McapRun r(path, mcap::Compression::kNone);
    for (int k = 0; k < 40; ++k) {
      r.scan(0.05 * k, sweeping_ranges(k));
      r.pose(0.05 * k, 1.0, 1.0, 0.0);
      r.camera(0.05 * k, 16, 16, constant_image(16, 5, 5, 5));
    }
  }
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(fs::file_size(path) / 3));
    const char junk[8] = {'\x55', '\x66', '\x77', '\x11', '\x22', '\x33', '\x44', '\x55'};
    f.write(junk, sizeof junk);
  }
  const std::string e = error_of(path);
  EXPECT_NE(e.find(path), std::string::npos) << e;
  EXPECT_NE(e.find("byte offset"), std::string::npos) << e;
  SampleOptions allow;
  allow.allow_damage = true;
  SampleSet set(16, 8);
  const RecordingStats s = add_recording_samples(path, "w", allow, set);
  EXPECT_FALSE(s.warnings.empty());
  EXPECT_GT(s.samples, 0);
  EXPECT_LT(s.samples, 40);
}

TEST(RecordingSamples, RefusesRecordingsWithoutCameraScanOrPose) {
  const std::string no_camera = path_for("no_camera.mcap");
  {
    McapRun r(no_camera, mcap::Compression::kZstd);
    r.scan(0, sweeping_ranges(0));
    r.pose(0, 1, 1, 0);
    r.tick(0);
  }
  std::string e = error_of(no_camera);
  EXPECT_NE(e.find("no bcnav/camera"), std::string::npos) << e;
  EXPECT_NE(e.find("bcnav/scan"), std::string::npos) << e << " (lists the topics it has)";
  const std::string no_scan = path_for("no_scan.mcap");
  {
    McapRun r(no_scan, mcap::Compression::kZstd);
    r.pose(0, 1, 1, 0);
    r.camera(0, 16, 16, constant_image(16, 1, 1, 1));
  }
  e = error_of(no_scan);
  EXPECT_NE(e.find("no bcnav/scan"), std::string::npos) << e;
}

TEST(RecordingSamples, RefusesFramesThatCannotBeResizedToTheInput) {
  const std::string path = path_for("odd_size.mcap");
  {
    McapRun r(path, mcap::Compression::kZstd);
    r.scan(0, sweeping_ranges(0));
    r.pose(0, 1, 1, 0);
    r.camera(0, 24, 24, constant_image(24, 1, 1, 1));
  }
  const std::string e = error_of(path, 16);
  EXPECT_NE(e.find(path), std::string::npos) << e;
  EXPECT_NE(e.find("bcnav/camera message #"), std::string::npos) << e;
  EXPECT_NE(e.find("24x24"), std::string::npos) << e;
  // Mono frames: the network takes RGB8.
  const std::string mono = path_for("mono.mcap");
  {
    McapRun r(mono, mcap::Compression::kZstd);
    r.scan(0, sweeping_ranges(0));
    r.pose(0, 1, 1, 0);
    r.camera(0, 16, 16, constant_image(16, 1, 1, 1), msg::ENCODING_MONO8);
  }
  EXPECT_NE(error_of(mono).find("RGB8"), std::string::npos);
}

}  // namespace
}  // namespace bcnav::tools::train
