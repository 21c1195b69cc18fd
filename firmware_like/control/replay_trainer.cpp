#include "firmware_like/control/replay_trainer.hpp"

#include <cstdio>
#include <stdexcept>

namespace bcnav::fw::control {

ReplayTrainer::ReplayTrainer(const ReplayOptions& options, std::size_t frame_bytes, int cells,
                             bool mirror_ok)
    : options_(options),
      buffer_(options.buffer, frame_bytes, cells),
      mirror_ok_(mirror_ok),
      batch_(options.batch),
      rng_(options.buffer.seed ^ 0x5DEECE66DULL),
      batch_rgb_(frame_bytes * static_cast<std::size_t>(options.batch)),
      batch_target_(static_cast<std::size_t>(cells) * static_cast<std::size_t>(options.batch)) {
  if (options.batch < 1) throw std::invalid_argument("replay: the batch must be at least 1");
  if (options.updates < 0) throw std::invalid_argument("replay: updates per frame must be >= 0");
}

void ReplayTrainer::add(std::span<const std::uint8_t> rgb, std::span<const float> target) {
  buffer_.add(rgb, target);
}

float ReplayTrainer::update(nn::Model& model) {
  if (buffer_.size() == 0) throw std::logic_error("ReplayTrainer::update: the buffer is empty");
  const std::size_t bytes = buffer_.frame_bytes();
  const auto cells = static_cast<std::size_t>(buffer_.cells());
  const int side = model.input_width();
  for (int b = 0; b < batch_; ++b) {
    const int slot = buffer_.sample(rng_);
    const auto out = std::span(batch_rgb_).subspan(std::size_t(b) * bytes, bytes);
    const auto out_cells = std::span(batch_target_).subspan(std::size_t(b) * cells, cells);
    learn::augment(options_.augment, rng_, side, model.input_height(), buffer_.frame(slot), out,
                   buffer_.target(slot), out_cells, mirror_ok_);
  }
  ++updates_;
  return model.train_batch(batch_rgb_, batch_target_, batch_);
}

std::string ReplayTrainer::describe() const {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "replay: %s buffer of %d frames (%.1f MiB, %d held), %d updates of batch %d per "
                "new frame, augmentation %s",
                learn::to_string(options_.buffer.rule), buffer_.capacity(),
                static_cast<double>(buffer_.memory_bytes()) / (1024.0 * 1024.0), buffer_.size(),
                options_.updates, batch_, learn::describe(options_.augment).c_str());
  return buf;
}

}  // namespace bcnav::fw::control
