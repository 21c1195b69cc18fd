// One network behind a run-time interface. The controller chooses the network from its command
// line, so it holds a Model: make_model() maps the choice onto the paper's Network<Arch>
// instantiations (a compile-time shape each) or onto a ConvNet (a run-time shape, minibatch
// training). Every call forwards to the network and allocates nothing (copy_weights_from
// checks the other model's type with a dynamic_cast).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "firmware_like/nn/arch.hpp"
#include "firmware_like/nn/convnet/convnet.hpp"
#include "firmware_like/nn/network.hpp"

namespace bcnav::fw::nn {

// The built-in network families (arch.hpp, convnet/convnet_arch.hpp).
enum class Shape : std::uint8_t { kPaper, kAuthors, kSmall, kConv };
const char* to_string(Shape shape);
std::optional<Shape> parse_shape(std::string_view text);

class Model {
 public:
  virtual ~Model() = default;

  virtual std::string describe() const = 0;  // "paper_arch(8)", "conv(64px, ...)"
  virtual int input_width() const = 0;
  virtual int input_height() const = 0;
  std::size_t input_size() const {
    return static_cast<std::size_t>(input_width()) * static_cast<std::size_t>(input_height()) * 3;
  }
  virtual int outputs() const = 0;
  // Same type and shape: weights can be copied between the two.
  virtual bool same_shape(const Model& other) const = 0;

  virtual void forward(std::span<const std::uint8_t> rgb, std::span<float> out) = 0;
  virtual void forward_int8(std::span<const std::uint8_t> rgb, std::span<float> out) = 0;
  // One online training sample, the paper's way (its passes of SGD). Returns the loss before
  // the sample changed the weights.
  virtual float train(std::span<const std::uint8_t> rgb, std::span<const float> target) = 0;
  // The largest batch train_batch() takes.
  virtual int batch_capacity() const = 0;
  // A minibatch update on n samples (frames back to back, targets n x outputs()); returns the
  // mean loss before it. The ConvNet makes one optimizer step over the batch; the paper's
  // networks, whose fused kernels step per sample, make n single-sample SGD steps.
  virtual float train_batch(std::span<const std::uint8_t> rgb, std::span<const float> target,
                            int n) = 0;
  virtual void refresh_int8() = 0;
  // Same shape only (checked; false and nothing copied otherwise).
  virtual bool copy_weights_from(const Model& other) = 0;
  virtual std::optional<WeightsError> save(const std::string& path) const = 0;
  virtual std::optional<WeightsError> load(const std::string& path) = 0;
  virtual std::uint64_t train_steps() const = 0;
  virtual Isa isa() const = 0;
  virtual int threads() const = 0;
};

struct ModelOptions {
  NetworkOptions network{};  // the paper's families
  ConvNetOptions conv{};     // the ConvNet (its seed is network.seed)
  int conv_input = 64;       // the ConvNet's input size, pixels
};

// The built-in network of `shape` with `outputs` cells (8, 12 or 24). Throws
// std::invalid_argument for any other count or a bad option.
std::unique_ptr<Model> make_model(Shape shape, int outputs, const ModelOptions& options);
inline std::unique_ptr<Model> make_model(Shape shape, int outputs, const NetworkOptions& options) {
  ModelOptions o;
  o.network = options;
  return make_model(shape, outputs, o);
}

// "paper_arch(8)" etc.
std::string describe(const Arch& arch);

}  // namespace bcnav::fw::nn
