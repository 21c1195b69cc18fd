// Shuffled minibatch epochs over the training samples (epoch_trainer.hpp).
#include "tools/train/epoch_trainer.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace bcnav::tools::train {

int updates_per_epoch(std::size_t n, int batch) {
  if (n == 0 || batch < 1) return 0;
  return std::max(1, static_cast<int>(n / static_cast<std::size_t>(batch)));
}

EpochTrainer::EpochTrainer(fw::nn::Model& model, const SampleSet& set, std::vector<int> train,
                           const EpochTrainerConfig& config)
    : model_(model),
      set_(set),
      order_(std::move(train)),
      config_(config),
      batch_(std::min<int>(config.batch, static_cast<int>(order_.size()))),
      updates_(train::updates_per_epoch(order_.size(), config.batch)),
      shuffle_rng_(config.seed ^ 0x73687566666C6521ULL),
      augment_rng_(config.seed ^ 0x6175676D656E7421ULL) {
  if (order_.empty()) throw std::invalid_argument("EpochTrainer: no training samples");
  if (config.batch < 1 || config.batch > model.batch_capacity()) {
    throw std::invalid_argument("EpochTrainer: batch " + std::to_string(config.batch) +
                                " outside 1.." + std::to_string(model.batch_capacity()));
  }
  if (model.input_size() != set.frame_bytes() || model.outputs() != set.cells()) {
    throw std::invalid_argument(
        "EpochTrainer: the network takes " + std::to_string(model.input_size()) + " bytes and " +
        std::to_string(model.outputs()) + " outputs, the samples have " +
        std::to_string(set.frame_bytes()) + " and " + std::to_string(set.cells()));
  }
  batch_rgb_.resize(set.frame_bytes() * static_cast<std::size_t>(batch_));
  batch_target_.resize(static_cast<std::size_t>(set.cells()) * static_cast<std::size_t>(batch_));
}

double EpochTrainer::run_epoch(const std::function<void(int, double)>& on_update) {
  for (std::size_t i = order_.size() - 1; i > 0; --i) {
    const std::size_t j = shuffle_rng_.next() % (i + 1);
    std::swap(order_[i], order_[j]);
  }
  const std::size_t bytes = set_.frame_bytes();
  const auto cells = static_cast<std::size_t>(set_.cells());
  const bool augment = config_.augment.any();
  double sum = 0.0;
  for (int u = 0; u < updates_; ++u) {
    for (int b = 0; b < batch_; ++b) {
      const auto i = static_cast<std::size_t>(order_[static_cast<std::size_t>(u * batch_ + b)]);
      const auto rgb = std::span(batch_rgb_).subspan(static_cast<std::size_t>(b) * bytes, bytes);
      const auto target =
          std::span(batch_target_).subspan(static_cast<std::size_t>(b) * cells, cells);
      if (augment) {
        fw::learn::augment(config_.augment, augment_rng_, set_.side(), set_.side(), set_.frame(i),
                           rgb, set_.labels(i), target, config_.mirror_ok);
      } else {
        std::copy_n(set_.frame(i).begin(), bytes, rgb.begin());
        std::copy_n(set_.labels(i).begin(), cells, target.begin());
      }
    }
    sum += model_.train_batch(batch_rgb_, batch_target_, batch_);
    if (on_update) on_update(u, sum / (u + 1));
  }
  return sum / updates_;
}

}  // namespace bcnav::tools::train
