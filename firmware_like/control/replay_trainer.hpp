// What the learner does with the samples the loop hands it when it learns from replay: keeps
// each new frame and its labels in a replay buffer (learn/replay_buffer.hpp: the newest N, or
// a reservoir that keeps older worlds too) and trains on minibatches drawn from the buffer,
// each sample augmented on the way (learn/augment.hpp: flip with mirrored cells, colour,
// noise). One object, used by both learners: inline (K updates per new frame, inside the
// tick) and threaded (updates as fast as its thread runs). Every buffer is reserved here;
// add() and update() allocate nothing. Deterministic for a seed.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "firmware_like/learn/augment.hpp"
#include "firmware_like/learn/replay_buffer.hpp"
#include "firmware_like/nn/model.hpp"
#include "firmware_like/nn/rng.hpp"

namespace bcnav::fw::control {

struct ReplayOptions {
  learn::ReplayConfig buffer{};  // capacity N, ring or reservoir, seed
  int updates = 1;               // K: minibatch updates per new frame (inline learner)
  int batch = 32;                // B
  learn::AugmentConfig augment{};
  std::string file;  // the buffer is loaded from here at start (if it exists) and saved at exit
};

class ReplayTrainer {
 public:
  // mirror_ok: the labels are boundary cells, so a flipped frame has mirrored labels.
  ReplayTrainer(const ReplayOptions& options, std::size_t frame_bytes, int cells, bool mirror_ok);

  void add(std::span<const std::uint8_t> rgb, std::span<const float> target);
  // One minibatch update of `model` from the buffer (which must not be empty); returns its loss.
  float update(nn::Model& model);

  const ReplayOptions& options() const { return options_; }
  const learn::ReplayBuffer& buffer() const { return buffer_; }
  int batch() const { return batch_; }
  std::uint64_t updates() const { return updates_; }
  // One line for the start-up print: N, K, B, the rule, the memory, the augmentation.
  std::string describe() const;

  std::optional<std::string> load(const std::string& path) { return buffer_.load(path); }
  std::optional<std::string> save(const std::string& path) const { return buffer_.save(path); }

 private:
  ReplayOptions options_;
  learn::ReplayBuffer buffer_;
  bool mirror_ok_;
  int batch_;
  nn::Rng rng_;
  std::vector<std::uint8_t> batch_rgb_;
  std::vector<float> batch_target_;
  std::uint64_t updates_ = 0;
};

}  // namespace bcnav::fw::control
