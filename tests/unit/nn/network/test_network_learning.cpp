// Online learning on a synthetic boundary task: each image shows a bright wall band whose
// horizontal position decides which outputs are active, the way a wall's bearing decides which
// boundary cells fire. The loss of single-sample online SGD must fall well below chance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "tests/unit/nn/network/tiny_nets.hpp"

namespace bcnav::fw::nn {
template class Network<test::kLearn>;
}  // namespace bcnav::fw::nn

namespace bcnav::fw::nn {
namespace {

using test::kLearn;

struct Sample {
  std::vector<std::uint8_t> image;
  std::vector<float> target;
};

// A dark textured floor with a bright vertical band (a wall edge) centred at column c; the
// targets are a bump over the outputs centred at the band's position.
Sample make_sample(Rng& rng) {
  Sample s;
  s.image.resize(kLearn.input_size());
  const float centre = rng.uniform01() * static_cast<float>(kLearn.in_w);
  const float half_width = 3.0f;
  for (int y = 0; y < kLearn.in_h; ++y) {
    for (int x = 0; x < kLearn.in_w; ++x) {
      const bool band = std::fabs(static_cast<float>(x) + 0.5f - centre) < half_width;
      for (int c = 0; c < 3; ++c) {
        const int noise = static_cast<int>(rng.next() >> 59);  // 0..31
        const int base = band ? 200 + 15 * c : 30 + 10 * c;
        s.image[(std::size_t(y) * kLearn.in_w + x) * 3 + c] =
            static_cast<std::uint8_t>(base + noise);
      }
    }
  }
  s.target.resize(kLearn.out);
  const float cell = centre / static_cast<float>(kLearn.in_w) * static_cast<float>(kLearn.out);
  for (int i = 0; i < kLearn.out; ++i) {
    const float d = static_cast<float>(i) + 0.5f - cell;
    s.target[i] = std::exp(-d * d / 2.0f);
  }
  return s;
}

TEST(NetworkLearning, OnlineLossFallsOnTheWallBandTask) {
  NetworkOptions o;
  o.seed = 3;
  // The paper's optimiser and two passes per sample; a larger step than its 0.001 so the
  // test needs a few hundred samples rather than tens of thousands.
  o.train.learning_rate = 0.01f;
  o.train.momentum = 0.9f;
  o.train.passes = 2;
  Network<kLearn> net(o);
  Rng rng(42);

  std::vector<Sample> held_out;
  for (int i = 0; i < 50; ++i) held_out.push_back(make_sample(rng));
  auto held_out_mse = [&] {
    double sum = 0.0;
    std::vector<float> out(kLearn.out);
    for (const Sample& s : held_out) {
      net.forward(s.image, out);
      for (int k = 0; k < kLearn.out; ++k) sum += (out[k] - s.target[k]) * (out[k] - s.target[k]);
    }
    return sum / (double(held_out.size()) * kLearn.out);
  };
  const double untrained = held_out_mse();

  constexpr int kSteps = 1000;
  constexpr int kWindow = 100;
  double last_window = 0.0;
  for (int step = 0; step < kSteps; ++step) {
    const Sample s = make_sample(rng);
    const float loss = net.train(s.image, s.target);
    ASSERT_TRUE(std::isfinite(loss)) << "step " << step;
    if (step >= kSteps - kWindow) last_window += loss;
  }
  last_window /= kWindow;
  const double trained = held_out_mse();
  std::printf(
      "MSE on 50 held-out samples: untrained %.4f, after %d samples %.4f; online loss of "
      "the last %d samples %.4f\n",
      untrained, kSteps, trained, kWindow, last_window);
  EXPECT_GT(untrained, 0.05);  // chance level for these targets
  EXPECT_LT(last_window, 0.01);
  EXPECT_LT(trained, 0.01);
}

}  // namespace
}  // namespace bcnav::fw::nn
