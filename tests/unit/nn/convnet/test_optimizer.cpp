// The optimizers on problems with known answers: each minimizes a quadratic; Adam's first step
// has the size of the learning rate; decoupled decay shrinks a weight with no gradient; the
// schedules and the weight average behave as documented.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "firmware_like/nn/optimizer.hpp"

namespace bcnav::fw::nn {
namespace {

TEST(Optimizer, EveryKindMinimizesAQuadratic) {
  for (const auto kind :
       {OptimizerKind::kSgdNesterov, OptimizerKind::kAdam, OptimizerKind::kAdamW}) {
    OptimizerConfig c;
    c.kind = kind;
    c.learning_rate = 0.05f;
    std::vector<float> p{3.0f, -2.0f}, g(2), m(2, 0.0f), v(2, 0.0f);
    for (std::uint64_t t = 1; t <= 2000; ++t) {
      g[0] = 2.0f * (p[0] - 1.0f);  // minimum at (1, -0.5)
      g[1] = 2.0f * (p[1] + 0.5f);
      optimizer_step(c, t, p.data(), g.data(), m.data(), v.data(), 2, true);
    }
    EXPECT_NEAR(p[0], 1.0f, 1e-2) << to_string(kind);
    EXPECT_NEAR(p[1], -0.5f, 1e-2) << to_string(kind);
  }
}

TEST(Optimizer, AdamFirstStepIsTheLearningRate) {
  OptimizerConfig c;
  c.kind = OptimizerKind::kAdam;
  c.learning_rate = 0.01f;
  float p = 1.0f, m = 0.0f, v = 0.0f;
  const float g = 123.0f;
  optimizer_step(c, 1, &p, &g, &m, &v, 1, false);
  EXPECT_NEAR(p, 0.99f, 1e-6);
}

TEST(Optimizer, DecoupledDecayShrinksOnlyDecayedWeights) {
  OptimizerConfig c;
  c.kind = OptimizerKind::kAdamW;
  c.learning_rate = 0.1f;
  c.weight_decay = 0.5f;
  float p = 2.0f, q = 2.0f, m = 0.0f, v = 0.0f, m2 = 0.0f, v2 = 0.0f;
  const float g = 0.0f;
  optimizer_step(c, 1, &p, &g, &m, &v, 1, true);
  optimizer_step(c, 1, &q, &g, &m2, &v2, 1, false);
  EXPECT_NEAR(p, 2.0f - 0.1f * 0.5f * 2.0f, 1e-6);
  EXPECT_EQ(q, 2.0f);
}

TEST(Optimizer, SchedulesAndWarmUp) {
  OptimizerConfig c;
  c.learning_rate = 1.0f;
  EXPECT_EQ(learning_rate(c, 1), 1.0f);
  EXPECT_EQ(learning_rate(c, 1000000), 1.0f);
  c.warmup_steps = 10;
  EXPECT_NEAR(learning_rate(c, 5), 0.5f, 1e-6);
  c.warmup_steps = 0;
  c.schedule = LrSchedule::kCosine;
  c.total_steps = 100;
  c.final_lr_ratio = 0.1f;
  EXPECT_NEAR(learning_rate(c, 0), 1.0f, 1e-6);
  EXPECT_NEAR(learning_rate(c, 50), 0.55f, 1e-6);
  EXPECT_NEAR(learning_rate(c, 100), 0.1f, 1e-6);
  EXPECT_NEAR(learning_rate(c, 500), 0.1f, 1e-6);  // stays at the floor
  c.schedule = LrSchedule::kStep;
  EXPECT_NEAR(learning_rate(c, 10), 1.0f, 1e-6);
  EXPECT_NEAR(learning_rate(c, 60), 1.0f / 3.0f, 1e-6);
  EXPECT_NEAR(learning_rate(c, 90), 0.1f, 1e-6);
  EXPECT_TRUE(check(c).empty());
  c.total_steps = 0;
  EXPECT_FALSE(check(c).empty());  // a falling schedule needs its length
}

TEST(Optimizer, WeightAverageFollowsSlowly) {
  std::vector<float> p(4, 1.0f), avg(4, 0.0f);
  for (std::uint64_t t = 1; t <= 5000; ++t) average_weights(0.99f, t, p.data(), avg.data(), 4);
  EXPECT_NEAR(avg[0], 1.0f, 1e-3);
  // After a jump, the average has moved about 1 - 0.99^10 of the way after ten steps.
  std::fill(p.begin(), p.end(), 2.0f);
  for (std::uint64_t t = 5001; t <= 5010; ++t) average_weights(0.99f, t, p.data(), avg.data(), 4);
  EXPECT_NEAR(avg[0], 1.0f + (1.0f - std::pow(0.99f, 10.0f)), 1e-3);
}

TEST(Optimizer, NamesRoundTrip) {
  for (const auto k : {OptimizerKind::kSgdNesterov, OptimizerKind::kAdam, OptimizerKind::kAdamW}) {
    EXPECT_EQ(parse_optimizer(to_string(k)), k);
  }
  for (const auto s : {LrSchedule::kConstant, LrSchedule::kCosine, LrSchedule::kStep}) {
    EXPECT_EQ(parse_lr_schedule(to_string(s)), s);
  }
  EXPECT_FALSE(parse_optimizer("rmsprop").has_value());
}

}  // namespace
}  // namespace bcnav::fw::nn
