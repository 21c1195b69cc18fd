// The optimizers a network trains with, over any block of parameters: the paper's SGD with
// Nesterov momentum, Adam and AdamW (decoupled weight decay), a learning-rate schedule with
// warm-up, and an exponential moving average of the weights (so that the weights frozen for
// testing do not depend on the last few hundred updates). Plain loops over spans; nothing
// allocates. The ConvNet uses these; the paper's Network keeps its fused SGD kernels.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace bcnav::fw::nn {

enum class OptimizerKind : std::uint8_t { kSgdNesterov, kAdam, kAdamW };
enum class LrSchedule : std::uint8_t { kConstant, kCosine, kStep };

const char* to_string(OptimizerKind kind);  // "sgd", "adam", "adamw"
std::optional<OptimizerKind> parse_optimizer(std::string_view text);
const char* to_string(LrSchedule schedule);  // "constant", "cosine", "step"
std::optional<LrSchedule> parse_lr_schedule(std::string_view text);

struct OptimizerConfig {
  OptimizerKind kind = OptimizerKind::kAdamW;
  float learning_rate = 1e-3f;
  float momentum = 0.9f;                                // SGD's Nesterov momentum
  float beta1 = 0.9f, beta2 = 0.999f, epsilon = 1e-8f;  // Adam
  float weight_decay = 0.0f;  // AdamW: decoupled; SGD and Adam: added to the gradient (L2)
  LrSchedule schedule = LrSchedule::kConstant;
  std::uint64_t total_steps = 0;   // cosine and step: the steps over which the rate falls
  std::uint64_t warmup_steps = 0;  // linear ramp from 0 over this many steps
  float final_lr_ratio = 0.05f;    // cosine ends at (and step falls to) this share of the rate
  float ema = 0.0f;                // weight averaging decay per step (e.g. 0.998); 0 = off
};

// Empty when usable, else what is wrong (for command-line checks).
std::string check(const OptimizerConfig& c);
std::string describe(const OptimizerConfig& c);

// The learning rate of update `step` (1-based).
float learning_rate(const OptimizerConfig& c, std::uint64_t step);

// One update of n parameters p from their gradient g, with the optimizer's state m (first
// moment or velocity) and v (second moment; unused by SGD). `decay`: weight decay applies
// to these parameters.
void optimizer_step(const OptimizerConfig& c, std::uint64_t step, float* p, const float* g,
                    float* m, float* v, std::size_t n, bool decay);

// avg <- d avg + (1 - d) p, with d ramped up as min(decay, (1 + step) / (10 + step)) so the
// average is not dominated by the initial weights.
void average_weights(float decay, std::uint64_t step, const float* p, float* avg, std::size_t n);

}  // namespace bcnav::fw::nn
