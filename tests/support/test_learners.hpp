// The learners the allocation and soak tests run the controller with, made in one place: the
// paper's network trained one sample at a time, or the ConvNet (64 px) trained from a replay
// buffer with augmentation, each inline (inside the tick) or on the learner thread.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <memory>
#include <utility>

#include "firmware_like/control/learner.hpp"
#include "firmware_like/control/replay_trainer.hpp"
#include "firmware_like/nn/model.hpp"

namespace bcnav::test {

inline constexpr int kReplayPixels = 64;  // the replay ConvNet's input, width = height

struct LearnerChoice {
  bool int8 = false;      // int8 inference, requantized after every update
  bool threaded = false;  // the learner thread (ThreadedLearner) instead of InlineLearner
  bool replay = false;    // the ConvNet from a replay buffer; else the paper's network
  int replay_capacity = 40;
};

inline std::unique_ptr<fw::control::Learner> make_test_learner(const LearnerChoice& c,
                                                               int cells = 8) {
  namespace nn = fw::nn;
  namespace control = fw::control;
  nn::NetworkOptions no;
  no.seed = 2;
  if (c.replay) {
    nn::ModelOptions mo;
    mo.network = no;
    mo.conv.batch = 8;
    mo.conv.optimizer.ema = 0.99f;
    mo.conv_input = kReplayPixels;
    control::ReplayOptions ro;
    ro.buffer.capacity = c.replay_capacity;
    ro.batch = 8;
    ro.updates = 2;
    ro.augment = fw::learn::default_augment();
    auto replay = std::make_unique<control::ReplayTrainer>(
        ro, std::size_t(kReplayPixels) * kReplayPixels * 3, cells, true);
    auto master = nn::make_model(nn::Shape::kConv, cells, mo);
    if (!c.threaded) {
      return std::make_unique<control::InlineLearner>(std::move(master), c.int8, std::move(replay));
    }
    std::array<std::unique_ptr<nn::Model>, 3> spares;
    for (auto& sp : spares) sp = nn::make_model(nn::Shape::kConv, cells, mo);
    return std::make_unique<control::ThreadedLearner>(std::move(master), std::move(spares), c.int8,
                                                      std::function<void()>{}, std::move(replay));
  }
  auto master = nn::make_model(nn::Shape::kPaper, cells, no);
  if (!c.threaded) return std::make_unique<control::InlineLearner>(std::move(master), c.int8);
  std::array<std::unique_ptr<nn::Model>, 3> spares;
  for (auto& s : spares) s = nn::make_model(nn::Shape::kPaper, cells, no);
  return std::make_unique<control::ThreadedLearner>(std::move(master), std::move(spares), c.int8);
}

}  // namespace bcnav::test
