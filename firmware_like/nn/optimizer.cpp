#include "firmware_like/nn/optimizer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace bcnav::fw::nn {

const char* to_string(OptimizerKind kind) {
  switch (kind) {
    case OptimizerKind::kSgdNesterov:
      return "sgd";
    case OptimizerKind::kAdam:
      return "adam";
    case OptimizerKind::kAdamW:
      return "adamw";
  }
  return "?";
}

std::optional<OptimizerKind> parse_optimizer(std::string_view text) {
  for (auto k : {OptimizerKind::kSgdNesterov, OptimizerKind::kAdam, OptimizerKind::kAdamW}) {
    if (text == to_string(k)) return k;
  }
  return std::nullopt;
}

const char* to_string(LrSchedule schedule) {
  switch (schedule) {
    case LrSchedule::kConstant:
      return "constant";
    case LrSchedule::kCosine:
      return "cosine";
    case LrSchedule::kStep:
      return "step";
  }
  return "?";
}

std::optional<LrSchedule> parse_lr_schedule(std::string_view text) {
  for (auto s : {LrSchedule::kConstant, LrSchedule::kCosine, LrSchedule::kStep}) {
    if (text == to_string(s)) return s;
  }
  return std::nullopt;
}

std::string check(const OptimizerConfig& c) {
  if (!(c.learning_rate > 0.0f && c.learning_rate <= 1.0f))
    return "learning rate must be in (0, 1]";
  if (!(c.momentum >= 0.0f && c.momentum < 1.0f)) return "momentum must be in [0, 1)";
  if (!(c.beta1 >= 0.0f && c.beta1 < 1.0f) || !(c.beta2 >= 0.0f && c.beta2 < 1.0f)) {
    return "Adam's betas must be in [0, 1)";
  }
  if (!(c.epsilon > 0.0f)) return "Adam's epsilon must be > 0";
  if (!(c.weight_decay >= 0.0f && c.weight_decay < 1.0f)) return "weight decay must be in [0, 1)";
  if (c.schedule != LrSchedule::kConstant && c.total_steps == 0) {
    return std::string("the ") + to_string(c.schedule) + " schedule needs its total steps";
  }
  if (!(c.final_lr_ratio >= 0.0f && c.final_lr_ratio <= 1.0f)) {
    return "the final learning-rate ratio must be in [0, 1]";
  }
  if (!(c.ema >= 0.0f && c.ema < 1.0f)) return "the weight average's decay must be in [0, 1)";
  return {};
}

std::string describe(const OptimizerConfig& c) {
  char buf[256];
  std::snprintf(
      buf, sizeof buf, "%s lr %g (%s%s%s), weight decay %g, %s", to_string(c.kind),
      static_cast<double>(c.learning_rate), to_string(c.schedule),
      c.schedule == LrSchedule::kConstant ? "" : (" over " + std::to_string(c.total_steps)).c_str(),
      c.warmup_steps ? (", warm-up " + std::to_string(c.warmup_steps)).c_str() : "",
      static_cast<double>(c.weight_decay),
      c.ema > 0.0f ? ("weights averaged (decay " + std::to_string(c.ema) + ")").c_str()
                   : "no weight averaging");
  return buf;
}

float learning_rate(const OptimizerConfig& c, std::uint64_t step) {
  double lr = c.learning_rate;
  if (c.warmup_steps > 0 && step < c.warmup_steps) {
    lr *= static_cast<double>(step) / static_cast<double>(c.warmup_steps);
  }
  if (c.schedule != LrSchedule::kConstant && c.total_steps > 0) {
    const double t = std::min(1.0, static_cast<double>(step) / static_cast<double>(c.total_steps));
    const double floor = c.final_lr_ratio;
    if (c.schedule == LrSchedule::kCosine) {
      lr *= floor + (1.0 - floor) * 0.5 * (1.0 + std::cos(std::numbers::pi * t));
    } else {  // step: full rate, then a third of the way down at 50 %, the floor from 75 %
      lr *= t < 0.5 ? 1.0 : t < 0.75 ? std::max(floor, 1.0 / 3.0) : floor;
    }
  }
  return static_cast<float>(lr);
}

void optimizer_step(const OptimizerConfig& c, std::uint64_t step, float* p, const float* g,
                    float* m, float* v, std::size_t n, bool decay) {
  const float lr = learning_rate(c, step);
  const float wd = decay ? c.weight_decay : 0.0f;
  switch (c.kind) {
    case OptimizerKind::kSgdNesterov: {
      // Keras' form: v = mu v - lr g; w += mu v - lr g.
      const float mu = c.momentum;
      for (std::size_t i = 0; i < n; ++i) {
        const float gi = g[i] + wd * p[i];
        m[i] = mu * m[i] - lr * gi;
        p[i] += mu * m[i] - lr * gi;
      }
      return;
    }
    case OptimizerKind::kAdam:
    case OptimizerKind::kAdamW: {
      const bool decoupled = c.kind == OptimizerKind::kAdamW;
      const float b1 = c.beta1, b2 = c.beta2;
      const auto t = static_cast<double>(std::max<std::uint64_t>(step, 1));
      const auto c1 = static_cast<float>(1.0 / (1.0 - std::pow(double(b1), t)));
      const auto c2 = static_cast<float>(1.0 / (1.0 - std::pow(double(b2), t)));
      for (std::size_t i = 0; i < n; ++i) {
        const float gi = decoupled ? g[i] : g[i] + wd * p[i];
        m[i] = b1 * m[i] + (1.0f - b1) * gi;
        v[i] = b2 * v[i] + (1.0f - b2) * gi * gi;
        const float update = (m[i] * c1) / (std::sqrt(v[i] * c2) + c.epsilon);
        p[i] -= lr * (update + (decoupled ? wd * p[i] : 0.0f));
      }
      return;
    }
  }
}

void average_weights(float decay, std::uint64_t step, const float* p, float* avg, std::size_t n) {
  const double ramp = (1.0 + static_cast<double>(step)) / (10.0 + static_cast<double>(step));
  const auto d = static_cast<float>(std::min<double>(decay, ramp));
  for (std::size_t i = 0; i < n; ++i) avg[i] = d * avg[i] + (1.0f - d) * p[i];
}

}  // namespace bcnav::fw::nn
