// Offline minibatch training over a fixed set of samples: each epoch visits the training
// samples in a fresh seeded shuffle and makes one update per full minibatch (the last, partial
// batch is left for the next shuffle; a set smaller than one batch is a single batch), each
// sample shown as a random augmentation of itself when augmentation is on. The same seed and
// samples give the same batches, augmentations and therefore the same weights.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "firmware_like/learn/augment.hpp"
#include "firmware_like/nn/model.hpp"
#include "firmware_like/nn/rng.hpp"
#include "tools/train/sample_set.hpp"

namespace bcnav::tools::train {

struct EpochTrainerConfig {
  int batch = 32;
  fw::learn::AugmentConfig augment{};  // AugmentConfig{} flips half the frames; none(): nothing
  bool mirror_ok = true;  // boundary cells can be mirrored with the frame; pose-derived cannot
  std::uint64_t seed = 1;
};

// Updates one epoch makes over n samples with minibatches of `batch`.
int updates_per_epoch(std::size_t n, int batch);

class EpochTrainer {
 public:
  // Throws std::invalid_argument when there are no training samples, the batch is outside
  // 1..model.batch_capacity(), or the network's sizes differ from the set's.
  EpochTrainer(fw::nn::Model& model, const SampleSet& set, std::vector<int> train,
               const EpochTrainerConfig& config);

  int updates_per_epoch() const { return updates_; }
  int batch() const { return batch_; }

  // One epoch; after each update on_update(update index from 0, mean loss so far this epoch).
  // Returns the epoch's mean training loss: the mean of the updates' losses, each the batch's
  // MSE before its update.
  double run_epoch(const std::function<void(int, double)>& on_update);

 private:
  fw::nn::Model& model_;
  const SampleSet& set_;
  std::vector<int> order_;
  EpochTrainerConfig config_;
  int batch_;
  int updates_;
  fw::nn::Rng shuffle_rng_;
  fw::nn::Rng augment_rng_;
  std::vector<std::uint8_t> batch_rgb_;
  std::vector<float> batch_target_;
};

}  // namespace bcnav::tools::train
