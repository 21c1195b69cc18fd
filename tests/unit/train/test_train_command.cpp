// bcnav-train end to end, in-process: two epochs on a tiny synthetic experiment (the loss falls,
// the outputs are written and load into a ConvNet), eval of the result on the held-out world
// (the same numbers as the training's last validation), and exit code 2 with a clear message
// for each kind of bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "firmware_like/nn/convnet/convnet.hpp"
#include "tests/support/synthetic_run.hpp"
#include "tests/support/temp_files.hpp"
#include "tests/unit/train/synthetic_recording.hpp"
#include "tools/train/commands.hpp"

namespace bcnav::tools::train {
namespace {

namespace fs = std::filesystem;
using bcnav::test::McapRun;
using test::constant_image;
using test::sweeping_ranges;

// A world's run: 10 s lockstep at 20 Hz, 16 x 16 frames at 10 Hz whose brightness says how far
// the wall ahead is (what the network can learn), tinted per world (what it should ignore).
void write_world(const std::string& path, int world) {
  McapRun r(path, mcap::Compression::kZstd);
  for (int k = 0; k < 200; ++k) {
    const double t = 0.05 * k;
    const std::vector<float> ranges = sweeping_ranges(k + 17 * world);
    r.scan(t, ranges);
    r.pose(t, 1.0, 1.0, 0.0);
    if (k % 2 == 0) {
      const double near = std::clamp((4.5 - ranges[0]) / 4.0, 0.0, 1.0);
      const auto v = static_cast<std::uint8_t>(std::lround(30 + 200 * near));
      r.camera(t, 16, 16,
               constant_image(16, v, static_cast<std::uint8_t>(v / 2 + 20 * world),
                              static_cast<std::uint8_t>(255 - v)));
    }
    r.tick(t);
  }
}

struct CommandResult {
  int code = -1;
  std::string out, err;
};

std::string read_all(std::FILE* f) {
  std::rewind(f);
  std::string s;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, n);
  std::fclose(f);
  return s;
}

CommandResult run(std::vector<std::string> args) {
  args.insert(args.begin(), "bcnav-train");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  std::FILE* out = std::tmpfile();
  std::FILE* err = std::tmpfile();
  CommandResult r;
  r.code = train_main(static_cast<int>(argv.size()), argv.data(), out, err);
  r.out = read_all(out);
  r.err = read_all(err);
  return r;
}

class TrainCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = bcnav::test::temp_path("train_command");
    fs::create_directories(dir_);
    for (int w = 1; w <= 3; ++w) write_world(world(w), w);
  }
  static std::string world(int w) { return dir_ + "/w" + std::to_string(w) + ".mcap"; }
  static std::string dir_;
};
std::string TrainCommand::dir_;

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

TEST_F(TrainCommand, TrainsTwoEpochsTheLossFallsAndTheOutputsLoad) {
  const std::string out = dir_ + "/out";
  const CommandResult r =
      run({"--net-input", "16", "--epochs", "2", "--batch", "8", "--lr", "0.003", "--val-worlds",
           "w3", "--augment", "flip=0.5", "--out", out, world(1), world(2), world(3)});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("epoch 1/2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("epoch 2/2"), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 2) << "one line per epoch\n" << r.out;

  const nlohmann::json s = read_json(out + "/summary.json");
  ASSERT_EQ(s["epochs"].size(), 2u);
  const double first = s["epochs"][0]["train_loss"], second = s["epochs"][1]["train_loss"];
  EXPECT_LT(second, first) << "the training loss falls";
  EXPECT_EQ(s["samples"]["train"], 200);
  EXPECT_EQ(s["samples"]["val"], 100);
  EXPECT_EQ(s["val_worlds"], nlohmann::json::array({"w3"}));
  EXPECT_EQ(s["updates_per_epoch"], 25);
  EXPECT_EQ(s["total_updates"], 50);
  EXPECT_EQ(s["final"]["val"]["frames"], 100);
  EXPECT_EQ(s["train_label_means"].size(), 8u);
  for (const auto& w : s["worlds"]) {
    EXPECT_EQ(w["samples"], 100);
    EXPECT_EQ(w["split"], w["world"] == "w3" ? "val" : "train");
  }
  const int best = s["best"]["epoch"];
  EXPECT_TRUE(best == 1 || best == 2);

  for (const char* name : {"/weights.bcnw", "/best.bcnw"}) {
    fw::nn::ConvNetOptions co;
    co.batch = 8;
    fw::nn::ConvNet net(fw::nn::conv_arch(8, 16), co);
    const auto e = net.load(out + name);
    EXPECT_FALSE(e.has_value()) << name << ": " << (e ? e->message : "");
    EXPECT_EQ(net.train_steps(), best == 1 && std::string(name) == "/best.bcnw" ? 25u : 50u)
        << name;
  }
  const cv::Mat curve = cv::imread(out + "/curve.png");
  EXPECT_GT(curve.cols, 100);
  EXPECT_GT(curve.rows, 100);

  // eval of the final weights on the held-out world, with the training labels' means: the
  // training's last validation, number for number.
  const CommandResult e =
      run({"eval", "--weights", out + "/weights.bcnw", "--net-input", "16", "--json",
           dir_ + "/eval.json", "--means-from", out + "/summary.json", world(3)});
  ASSERT_EQ(e.code, 0) << e.err;
  EXPECT_NE(e.out.find("w3"), std::string::npos) << e.out;
  const nlohmann::json j = read_json(dir_ + "/eval.json");
  EXPECT_EQ(j["all"]["frames"], 100);
  for (const char* key :
       {"mse", "front_mse", "cell0_mse", "mean_baseline_mse", "blocked_ahead_right"}) {
    EXPECT_DOUBLE_EQ(j["all"][key].get<double>(), s["final"]["val"][key].get<double>()) << key;
  }
  EXPECT_EQ(j["per_world"]["w3"]["frames"], 100);
  // The input size comes from the weights file when --net-input is not given.
  EXPECT_EQ(run({"eval", "--weights", out + "/weights.bcnw", world(3)}).code, 0);
  // A weights file of other cells is refused.
  const CommandResult cells =
      run({"eval", "--weights", out + "/weights.bcnw", "--cells", "b12", world(3)});
  EXPECT_EQ(cells.code, 2);
  EXPECT_NE(cells.err.find("8 outputs"), std::string::npos) << cells.err;
}

void expect_bad_input(const CommandResult& r, const std::string& says) {
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(says), std::string::npos) << "expected '" << says << "' in: " << r.err;
}

TEST_F(TrainCommand, BadInputIsExitCode2WithWhatWasWrong) {
  const std::string out = dir_ + "/bad_out";
  const std::string missing = dir_ + "/missing.mcap";
  expect_bad_input(run({"--net-input", "16", "--out", out, missing}), missing);
  expect_bad_input(run({"--net-input", "16", "--out", out, "--val-worlds", "w9", world(1)}), "w9");
  expect_bad_input(run({"--out", out, world(1)}), "cannot be area-averaged");  // 16 px < 64
  expect_bad_input(run({"--net-input", "16", "--out", out, "--val-worlds", "w1", world(1)}),
                   "no training samples");
  expect_bad_input(run({"--net-input", "16", "--cells", "b9", world(1)}), "--cells");
  expect_bad_input(run({"eval", "--weights", missing, world(1)}), missing);

  const std::string corrupt = dir_ + "/corrupt.mcap";
  std::ofstream(corrupt) << "this is not an MCAP file at all";
  expect_bad_input(run({"--net-input", "16", "--out", out, corrupt}), corrupt);

  const std::string late_scans = dir_ + "/late_scans.mcap";  // every frame before any scan
  {
    McapRun r(late_scans, mcap::Compression::kZstd);
    for (int k = 0; k < 5; ++k) r.camera(0.1 * k, 16, 16, constant_image(16, 1, 2, 3));
    r.scan(1.0, sweeping_ranges(0));
    r.pose(1.0, 1, 1, 0);
  }
  expect_bad_input(run({"--net-input", "16", "--out", out, late_scans}), "no samples");

  const std::string no_camera = dir_ + "/no_camera.mcap";
  {
    McapRun r(no_camera, mcap::Compression::kZstd);
    r.scan(0, sweeping_ranges(0));
    r.pose(0, 1, 1, 0);
  }
  expect_bad_input(run({"--net-input", "16", "--out", out, no_camera}), "no bcnav/camera");
  EXPECT_FALSE(fs::exists(out + "/weights.bcnw")) << "nothing written on bad input";
  EXPECT_EQ(run({"--help"}).code, 0);
}

}  // namespace
}  // namespace bcnav::tools::train
