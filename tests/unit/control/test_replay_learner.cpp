// Learning from replay: the ReplayTrainer's minibatches come from the buffer (augmented,
// mirrored cells included), the inline learner does K updates per new sample, the threaded
// one trains on between samples and publishes weights, the buffer survives from run to run
// through its file, and a lockstep run that learns from replay is reproducible bit for bit.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <thread>
#include <vector>

#include "firmware_like/control/controller.hpp"
#include "firmware_like/control/learner.hpp"
#include "hal/loopback/loopback_board.hpp"
#include "sim_backend/simulation/simulation.hpp"

namespace bcnav::test {
namespace {

using namespace std::chrono_literals;
using namespace bcnav::fw;

constexpr int kSide = 32;

std::unique_ptr<nn::Model> conv(std::uint64_t seed) {
  nn::ModelOptions mo;
  mo.network.seed = seed;
  mo.conv.batch = 4;
  mo.conv_input = kSide;
  return nn::make_model(nn::Shape::kConv, 8, mo);
}

control::ReplayOptions options(int updates) {
  control::ReplayOptions o;
  o.buffer.capacity = 16;
  o.buffer.seed = 3;
  o.batch = 4;
  o.updates = updates;
  o.augment = learn::default_augment();
  return o;
}

std::unique_ptr<control::ReplayTrainer> trainer(int updates) {
  return std::make_unique<control::ReplayTrainer>(options(updates), std::size_t(kSide) * kSide * 3,
                                                  8, true);
}

std::vector<std::uint8_t> image(int pattern) {
  std::vector<std::uint8_t> v(std::size_t(kSide) * kSide * 3);
  for (std::size_t i = 0; i < v.size(); ++i) {
    v[i] = static_cast<std::uint8_t>((i * 7 + static_cast<std::size_t>(pattern) * 13) % 251);
  }
  return v;
}

TEST(ReplayLearner, InlineDoesKUpdatesPerSampleAndReportsTheLossBeforeThem) {
  control::InlineLearner learner(conv(5), false, trainer(3));
  auto untouched = conv(5);
  std::vector<float> target(8, 0.3f), out(8);
  const auto img = image(1);
  untouched->forward(img, out);
  double expected = 0.0;
  for (int i = 0; i < 8; ++i) expected += (out[i] - 0.3) * (out[i] - 0.3);
  learner.submit(img, target, 7);
  control::TrainResult r;
  ASSERT_TRUE(learner.take_result(r));
  EXPECT_FLOAT_EQ(r.loss, static_cast<float>(expected / 8.0));
  EXPECT_EQ(learner.master().train_steps(), 3u);
  EXPECT_EQ(learner.stats().updates, 3u);
  EXPECT_EQ(learner.replay()->buffer().size(), 1);
  for (int i = 0; i < 30; ++i) learner.submit(image(i), target, i);
  EXPECT_EQ(learner.replay()->buffer().size(), 16);
  EXPECT_EQ(learner.replay()->buffer().seen(), 31u);
  EXPECT_EQ(learner.master().train_steps(), 93u);
}

TEST(ReplayLearner, RefusesABufferThatDoesNotFitTheNetwork) {
  auto wrong =
      std::make_unique<control::ReplayTrainer>(options(1), std::size_t(64) * 64 * 3, 8, true);
  EXPECT_THROW(control::InlineLearner(conv(1), false, std::move(wrong)), std::invalid_argument);
}

TEST(ReplayLearner, ThreadedTrainsBetweenSamplesAndPublishes) {
  std::array<std::unique_ptr<nn::Model>, 3> spares{conv(1), conv(2), conv(3)};
  control::ThreadedLearner learner(conv(5), std::move(spares), false, {}, trainer(1));
  std::vector<float> target(8, 0.6f);
  learner.submit(image(1), target, 1);
  // One sample: the learner keeps training on it (and its augmented copies) by itself.
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (learner.stats().updates < 20 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(5ms);
  }
  learner.poll();
  learner.stop();
  const control::LearnerStats s = learner.stats();
  EXPECT_GE(s.updates, 20u);
  EXPECT_EQ(s.samples, 1u);
  EXPECT_GE(s.weight_swaps, 1u);
  EXPECT_GE(s.staleness_max_ms, s.staleness_mean_ms);
  EXPECT_GT(s.staleness_mean_ms, 0.0);
  // The weights the loop took are trained ones.
  std::vector<float> a(8), b(8);
  learner.inference().forward(image(1), a);
  conv(5)->forward(image(1), b);
  EXPECT_NE(a, b);
}

TEST(ReplayLearner, TheBufferCarriesOverToTheNextRun) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("bcnav_replay_" + std::to_string(::getpid()) + ".bin"))
                               .string();
  std::vector<float> target(8, 0.5f);
  {
    control::InlineLearner learner(conv(5), false, trainer(1));
    for (int i = 0; i < 10; ++i) learner.submit(image(i), target, i);
    ASSERT_FALSE(learner.replay()->save(path).has_value());
  }
  auto next = trainer(1);
  ASSERT_FALSE(next->load(path).has_value());
  EXPECT_EQ(next->buffer().size(), 10);
  EXPECT_EQ(next->buffer().seen(), 10u);
  std::filesystem::remove(path);
}

// Two lockstep runs in which the CNN drives and learns from replay, with augmentation: the same
// drive commands (digest) and the same weights, bit for bit.
TEST(ReplayLearner, ALockstepRunIsReproducible) {
  auto run_once = [] {
    sim::SimConfig sc;
    sc.camera.width = kSide;
    sc.camera.height = kSide;
    hal::loopback::LoopbackBoard board(sc, 20s);
    control::InlineLearner learner(conv(5), false, trainer(2));
    control::EventLog log("");
    control::ControllerConfig config;
    config.mode = control::Mode::kTrainCnn;
    config.cnn_policy = control::CnnPolicy::kClearance;
    config.monitor.image_width = kSide;
    config.monitor.image_height = kSide;
    control::Controller controller(board.board(), learner, log, config);
    std::atomic<bool> stop{false};
    controller.run(stop, 300 * 50'000'000LL);
    board.stop();
    std::vector<float> w(8);
    learner.inference().forward(image(3), w);
    return std::make_pair(controller.summary().drive_digest, w);
  };
  const auto a = run_once();
  const auto b = run_once();
  EXPECT_EQ(a.first, b.first);
  EXPECT_EQ(a.second, b.second);
}

}  // namespace
}  // namespace bcnav::test
