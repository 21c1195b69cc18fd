// The ConvNet as a whole: its minibatch gradient (through batch norm, both dense layers and
// every convolution) against finite differences of its own loss, learning a task with a known
// answer, determinism, the weight hand-over, int8 against float, and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "tests/unit/nn/convnet/convnet_test_util.hpp"

namespace bcnav::fw::nn {
namespace {

using test::tiny_arch;

ConvNetOptions sgd_unit_step(Isa isa) {
  return test::sgd_unit_step(isa, 4);
}

// The gradient of the batch's mean MSE (what train_batch reports, before its update, with the
// batch's own normalization statistics), parameter by parameter.
void check_gradient(Isa isa) {
  const ConvNetArch a = tiny_arch();
  ConvNet net(a, sgd_unit_step(isa));
  std::mt19937 gen(3);
  std::vector<std::uint8_t> rgb;
  std::vector<float> target;
  test::batch_of(a.in, 4, gen, rgb, target);
  for (float& t : target) t = 0.2f + 0.6f * t;
  const ConvNetLayout L = ConvNetLayout::of(a);
  std::vector<std::size_t> probe;
  for (int l = 0; l < a.layers; ++l) {
    probe.push_back(L.conv_w[l].at + 5);
    probe.push_back(L.conv_w[l].at + L.conv_w[l].n - 3);
    probe.push_back(L.bn_gamma[l].at + 2);
    probe.push_back(L.bn_beta[l].at + 7);
  }
  probe.push_back(L.head_w.at + 11);
  probe.push_back(L.head_b.at + 1);
  probe.push_back(L.out_w.at + 4);
  probe.push_back(L.out_b.at + 2);
  test::expect_gradient_matches_finite_differences(net, rgb, target, 4, probe, isa_name(isa));
}

TEST(ConvNet, GradientMatchesFiniteDifferencesPortable) {
  check_gradient(Isa::kPortable);
}

TEST(ConvNet, GradientMatchesFiniteDifferencesBestIsa) {
  check_gradient(best_isa());
}

float mean_loss(ConvNet& net, const std::vector<test::Sample>& samples) {
  double s = 0.0;
  std::vector<float> out(3);
  for (const auto& x : samples) {
    net.forward(x.rgb, out);
    for (int i = 0; i < 3; ++i) s += (out[i] - x.target[i]) * (out[i] - x.target[i]);
  }
  return static_cast<float>(s / (3.0 * double(samples.size())));
}

TEST(ConvNet, LearnsWhereTheBarIs) {
  for (const Loss loss : {Loss::kMse, Loss::kBce}) {
    ConvNetOptions o;
    o.batch = 16;
    o.loss = loss;
    o.optimizer.ema = 0.99f;
    ConvNet net(tiny_arch(), o);
    std::mt19937 gen(1);
    std::vector<test::Sample> held_out;
    for (int i = 0; i < 60; ++i) held_out.push_back(test::bar_sample(16, gen));
    const float before = mean_loss(net, held_out);
    std::vector<std::uint8_t> rgb;
    std::vector<float> target;
    for (int step = 0; step < 400; ++step) {
      test::batch_of(16, 16, gen, rgb, target);
      net.train_batch(rgb, target, 16);
    }
    const float after = mean_loss(net, held_out);
    EXPECT_LT(after, 0.05f) << to_string(loss) << " before " << before;
    EXPECT_LT(after, 0.3f * before) << to_string(loss);
    EXPECT_EQ(net.train_steps(), 400u);
  }
}

TEST(ConvNet, SameSeedSameSamplesSameBits) {
  ConvNetOptions o;
  o.batch = 8;
  o.optimizer.ema = 0.9f;
  ConvNet a(tiny_arch(), o), b(tiny_arch(), o);
  std::mt19937 ga(5), gb(5);
  std::vector<std::uint8_t> rgb;
  std::vector<float> target;
  for (int step = 0; step < 20; ++step) {
    test::batch_of(16, 8, ga, rgb, target);
    const float la = a.train_batch(rgb, target, 8);
    test::batch_of(16, 8, gb, rgb, target);
    const float lb = b.train_batch(rgb, target, 8);
    ASSERT_EQ(la, lb);
  }
  const auto pa = a.inference_params();
  const auto pb = b.inference_params();
  ASSERT_TRUE(std::equal(pa.begin(), pa.end(), pb.begin()));
  o.seed = 2;
  ConvNet c(tiny_arch(), o);
  EXPECT_FALSE(std::equal(c.params().begin(), c.params().end(), a.params().begin()));
}

TEST(ConvNet, HandOverCopiesTheInferenceWeights) {
  ConvNetOptions o;
  o.batch = 8;
  o.optimizer.ema = 0.95f;
  ConvNet learner(tiny_arch(), o), inference(tiny_arch(), o);
  std::mt19937 gen(7);
  std::vector<std::uint8_t> rgb;
  std::vector<float> target;
  for (int step = 0; step < 30; ++step) {
    test::batch_of(16, 8, gen, rgb, target);
    learner.train_batch(rgb, target, 8);
  }
  ASSERT_TRUE(inference.copy_weights_from(learner));
  const test::Sample s = test::bar_sample(16, gen);
  std::vector<float> x(3), y(3);
  learner.forward(s.rgb, x);
  inference.forward(s.rgb, y);
  EXPECT_EQ(x, y);
  ConvNetArch other = tiny_arch();
  other.head = 16;
  ConvNet different(other, o);
  EXPECT_FALSE(different.copy_weights_from(learner));
}

TEST(ConvNet, Int8FollowsFloat) {
  ConvNetOptions o;
  o.batch = 16;
  ConvNet net(tiny_arch(), o);
  std::mt19937 gen(11);
  std::vector<std::uint8_t> rgb;
  std::vector<float> target;
  for (int step = 0; step < 200; ++step) {
    test::batch_of(16, 16, gen, rgb, target);
    net.train_batch(rgb, target, 16);
  }
  std::vector<test::Sample> frames;
  for (int i = 0; i < 40; ++i) frames.push_back(test::bar_sample(16, gen));
  std::vector<float> f(3), q(3);
  for (int i = 0; i < 16; ++i) net.forward(frames[i].rgb, f);  // calibration
  EXPECT_THROW(ConvNet(tiny_arch(), o).refresh_int8(), std::logic_error);
  net.refresh_int8();
  double worst = 0.0, sum = 0.0;
  for (const auto& s : frames) {
    net.forward(s.rgb, f);
    net.forward_int8(s.rgb, q);
    for (int i = 0; i < 3; ++i) {
      worst = std::max(worst, double(std::abs(f[i] - q[i])));
      sum += std::abs(f[i] - q[i]);
    }
  }
  EXPECT_LT(worst, 0.08);
  EXPECT_LT(sum / (3.0 * double(frames.size())), 0.02);
}

// Output weights scale each output's share of the gradient: the output bias, whose gradient is
// that output's alone, moves 0x, 1x and 2x as far as without weights in the first update.
TEST(ConvNet, OutputWeightsScaleEachOutputsGradient) {
  const ConvNetArch a = tiny_arch();
  std::mt19937 gen(5);
  std::vector<std::uint8_t> rgb;
  std::vector<float> target;
  test::batch_of(a.in, 4, gen, rgb, target);
  ConvNetOptions plain_options = sgd_unit_step(Isa::kPortable);
  ConvNetOptions weighted_options = plain_options;
  weighted_options.output_weights = {0.0f, 1.0f, 2.0f};
  ConvNet plain(a, plain_options), weighted(a, weighted_options);
  const std::size_t b = ConvNetLayout::of(a).out_b.at;
  const std::vector<float> before(plain.params().begin() + b, plain.params().begin() + b + 3);
  const float plain_loss = plain.train_batch(rgb, target, 4);
  // The loss reported is the plain mean, whatever the weights.
  EXPECT_FLOAT_EQ(weighted.train_batch(rgb, target, 4), plain_loss);
  for (int j = 0; j < 3; ++j) {
    const float moved = plain.params()[b + j] - before[j];
    ASSERT_GT(std::abs(moved), 1e-5f) << j;
    EXPECT_NEAR(weighted.params()[b + j] - before[j], weighted_options.output_weights[j] * moved,
                1e-5f * std::abs(moved) + 1e-7f)
        << j;
  }
  ConvNetOptions wrong = plain_options;
  wrong.output_weights = {1.0f, 1.0f};  // 2 for 3 outputs
  EXPECT_THROW(ConvNet(a, wrong), std::invalid_argument);
  wrong.output_weights = {1.0f, -1.0f, 1.0f};
  EXPECT_THROW(ConvNet(a, wrong), std::invalid_argument);
  wrong.output_weights = {1.0f, std::nanf(""), 1.0f};
  EXPECT_THROW(ConvNet(a, wrong), std::invalid_argument);
}

TEST(ConvNet, RefusesBadInput) {
  ConvNetOptions o;
  o.batch = 4;
  ConvNet net(tiny_arch(), o);
  std::vector<std::uint8_t> rgb(16 * 16 * 3 * 2);
  std::vector<float> target(6, 0.5f), out(3);
  EXPECT_THROW(net.train_batch(rgb, target, 3), std::invalid_argument);  // sizes disagree
  EXPECT_THROW(net.train_batch(rgb, target, 0), std::invalid_argument);
  target[4] = std::nanf("");
  EXPECT_THROW(net.train_batch(rgb, target, 2), std::invalid_argument);
  EXPECT_THROW(net.forward(std::span(rgb).first(16 * 16 * 3 - 1), out), std::invalid_argument);
  ConvNetArch bad = tiny_arch();
  bad.channels[1] = 20;
  EXPECT_THROW(ConvNet(bad, o), std::invalid_argument);
  o.batch = 0;
  EXPECT_THROW(ConvNet(tiny_arch(), o), std::invalid_argument);
}

}  // namespace
}  // namespace bcnav::fw::nn
