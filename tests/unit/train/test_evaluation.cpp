// The validation measures on hand-made predictions: all-cell, front-cell (b8: cells 7, 0, 1) and
// cell 0 MSE, the per-cell-mean predictor, and the clearance policy's blocked-ahead agreement.
#include <gtest/gtest.h>

#include <cmath>

#include "tools/train/evaluation.hpp"

namespace bcnav::tools::train {
namespace {

SampleSet two_frames() {
  SampleSet set(16, 8);
  set.world_index("w");
  std::vector<std::uint8_t> frame(set.frame_bytes(), 100);
  std::vector<float> blocked(8, 0.5f);
  blocked[0] = 1.0f;  // a wall right ahead
  set.add(frame, blocked, 0, 0.0);
  std::fill(frame.begin(), frame.end(), std::uint8_t{30});
  set.add(frame, std::vector<float>(8, 0.0f), 0, 0.1);
  return set;
}

TEST(Evaluation, MeasuresMatchTheirDefinitions) {
  const SampleSet set = two_frames();
  const std::vector<int> idx = {0, 1};
  std::vector<float> pred(16, 0.5f);              // frame 0: cell 0 off by 0.5
  std::fill(pred.begin() + 8, pred.end(), 0.1f);  // frame 1: every cell off by 0.1
  const std::vector<float> means = label_means(set, idx);
  ASSERT_EQ(means.size(), 8u);
  EXPECT_FLOAT_EQ(means[0], 0.5f);
  EXPECT_FLOAT_EQ(means[3], 0.25f);
  const PredictionMetrics m = score(set, idx, pred, means, "b8");
  EXPECT_EQ(m.frames, 2);
  EXPECT_NEAR(m.mse, (0.25 / 8 + 0.01) / 2, 1e-7);
  EXPECT_NEAR(m.front_mse, (0.25 + 3 * 0.01) / 6, 1e-7);
  EXPECT_NEAR(m.cell0_mse, (0.25 + 0.01) / 2, 1e-7);
  EXPECT_NEAR(m.mean_baseline_mse, (0.25 + 7 * 0.0625) / 8, 1e-7);
  // Clearance: blocked when cell 0 >= 0.9. Frame 0 is blocked and predicted open (false open),
  // frame 1 open both ways.
  EXPECT_EQ(m.blocked_rule, "clearance");
  EXPECT_EQ(m.blocked.frames, 2);
  EXPECT_EQ(m.blocked.right, 1);
  EXPECT_EQ(m.blocked.truly_blocked, 1);
  EXPECT_EQ(m.blocked.false_open, 1);
  EXPECT_EQ(m.blocked.false_blocked, 0);
  EXPECT_DOUBLE_EQ(m.blocked_rates.right, 0.5);
  EXPECT_DOUBLE_EQ(m.blocked_rates.false_open, 1.0);
}

TEST(Evaluation, PerfectPredictionsScoreZeroAndNoMeansNoBaseline) {
  const SampleSet set = two_frames();
  const std::vector<int> idx = {0, 1};
  std::vector<float> pred;
  for (int i : idx) {
    const auto l = set.labels(static_cast<std::size_t>(i));
    pred.insert(pred.end(), l.begin(), l.end());
  }
  const PredictionMetrics m = score(set, idx, pred, {}, "b8");
  EXPECT_EQ(m.mse, 0.0);
  EXPECT_EQ(m.front_mse, 0.0);
  EXPECT_TRUE(std::isnan(m.mean_baseline_mse));
  EXPECT_DOUBLE_EQ(m.blocked_rates.right, 1.0);
  // Grid cells drive nothing: no blocked-ahead rule.
  const PredictionMetrics g = score(set, idx, pred, {}, "g24");
  EXPECT_EQ(g.blocked_rule, "");
  EXPECT_EQ(g.blocked.frames, 0);
  // No samples: NaN measures, zero frames.
  const PredictionMetrics none = score(set, {}, {}, {}, "b8");
  EXPECT_EQ(none.frames, 0);
  EXPECT_TRUE(std::isnan(none.mse));
  EXPECT_THROW(score(set, idx, std::vector<float>(3), {}, "b8"), std::invalid_argument);
}

TEST(Evaluation, PredictIsTheNetworksForwardPerSample) {
  const SampleSet set = two_frames();
  fw::nn::ModelOptions mo;
  mo.conv_input = 16;
  mo.conv.batch = 2;
  auto model = fw::nn::make_model(fw::nn::Shape::kConv, 8, mo);
  const std::vector<int> idx = {1, 0};
  const std::vector<float> pred = predict(*model, set, idx);
  ASSERT_EQ(pred.size(), 16u);
  std::vector<float> one(8);
  model->forward(set.frame(0), one);
  for (std::size_t c = 0; c < 8; ++c) EXPECT_EQ(pred[8 + c], one[c]);
  EXPECT_NE(pred[0], pred[8]) << "different frames, different outputs";
  auto wrong = fw::nn::make_model(fw::nn::Shape::kConv, 12, mo);
  EXPECT_THROW(predict(*wrong, set, idx), std::invalid_argument);
}

}  // namespace
}  // namespace bcnav::tools::train
