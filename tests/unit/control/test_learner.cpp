// The learners: the inline one trains inside the call; the threaded one trains on its own
// thread and hands weights over through the triple buffer without the caller ever waiting.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>
#include <vector>

#include "firmware_like/control/learner.hpp"

namespace bcnav::test {
namespace {

using namespace bcnav::fw;

std::vector<std::uint8_t> image(int side, int pattern) {
  std::vector<std::uint8_t> v(static_cast<std::size_t>(side * side * 3));
  for (std::size_t i = 0; i < v.size(); ++i)
    v[i] = static_cast<std::uint8_t>((i * 7 + static_cast<std::size_t>(pattern) * 13) % 251);
  return v;
}

std::unique_ptr<nn::Model> small(std::uint64_t seed) {
  nn::NetworkOptions no;
  no.seed = seed;
  return nn::make_model(nn::Shape::kSmall, 8, no);
}

TEST(InlineLearner, TrainsTwoPassesPerSampleAndMatchesTheNetworkCalledDirectly) {
  control::InlineLearner learner(small(5), /*int8=*/false);
  auto direct = small(5);
  const auto img = image(128, 1);
  std::vector<float> target(8, 0.3f);
  learner.submit(img, target, 42);
  const float expected = direct->train(img, target);
  fw::control::TrainResult r;
  ASSERT_TRUE(learner.take_result(r));
  EXPECT_FALSE(learner.take_result(r)) << "one result per sample";
  EXPECT_EQ(r.loss, expected);
  EXPECT_EQ(r.stamp_ns, 42);
  EXPECT_FLOAT_EQ(r.label_mean, 0.3f);
  EXPECT_EQ(learner.stats().samples, 1u);
  EXPECT_EQ(learner.master().train_steps(), 2u);
  std::vector<float> a(8), b(8);
  learner.inference().forward(img, a);
  direct->forward(img, b);
  EXPECT_EQ(a, b);
}

TEST(ThreadedLearner, HandsTrainedWeightsOverAtPollAndMatchesInlineTraining) {
  std::array<std::unique_ptr<nn::Model>, 3> spares{small(1), small(2), small(3)};
  control::ThreadedLearner learner(small(5), std::move(spares), /*int8=*/false);
  control::InlineLearner reference(small(5), false);
  const auto img = image(128, 2);
  std::vector<float> target(8, 0.7f);

  // Before any training the inference network has the master's initial weights.
  std::vector<float> a(8), b(8);
  learner.inference().forward(img, a);
  reference.inference().forward(img, b);
  EXPECT_EQ(a, b);

  learner.submit(img, target, 7);  // trains on its own thread
  reference.submit(img, target, 7);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (learner.stats().samples < 1 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(learner.stats().samples, 1u);
  fw::control::TrainResult got, want;
  ASSERT_TRUE(learner.take_result(got));
  ASSERT_TRUE(reference.take_result(want));
  EXPECT_EQ(got.loss, want.loss);
  EXPECT_EQ(got.stamp_ns, 7);
  // Not yet handed over: the loop still infers with the old weights until its tick boundary.
  learner.inference().forward(img, a);
  EXPECT_EQ(a, b) << "the old weights until the tick boundary";
  learner.poll();
  EXPECT_EQ(learner.stats().weight_swaps, 1u);
  learner.inference().forward(img, a);
  reference.inference().forward(img, b);
  EXPECT_EQ(a, b) << "the handed-over weights are the master's after the same update";
  learner.stop();
}

TEST(ThreadedLearner, ASampleReplacedBeforeTrainingIsCountedAsDropped) {
  std::array<std::unique_ptr<nn::Model>, 3> spares{small(1), small(2), small(3)};
  control::ThreadedLearner learner(small(5), std::move(spares), false);
  const auto img = image(128, 3);
  std::vector<float> target(8, 0.5f);
  for (int i = 0; i < 50; ++i) learner.submit(img, target, i);  // far faster than training
  learner.stop();
  const auto s = learner.stats();
  EXPECT_GT(s.dropped, 0u);
  EXPECT_LE(s.samples + s.dropped, 50u);
  EXPECT_GE(s.samples + s.dropped, 49u);  // at most the last one is still waiting
}

TEST(Model, RefusesToCopyWeightsFromAnotherArchitecture) {
  auto a = small(1);
  nn::NetworkOptions no;
  auto b = nn::make_model(nn::Shape::kSmall, 12, no);
  EXPECT_FALSE(a->copy_weights_from(*b));
  EXPECT_THROW(nn::make_model(nn::Shape::kPaper, 9, no), std::invalid_argument);
  EXPECT_EQ(b->describe(), "small_arch(12)");
}

}  // namespace
}  // namespace bcnav::test
