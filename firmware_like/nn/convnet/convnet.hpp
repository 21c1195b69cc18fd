// A small convolutional network made to generalise across textures, trained in minibatches.
//
// Shape in convnet_arch.hpp. Training takes a batch of up to `batch` samples at once (B fixed
// when the network is made): the forward pass keeps every sample's activations, batch
// normalization uses the batch's statistics (and keeps running ones for inference), and one
// optimizer step (optimizer.hpp: SGD-Nesterov, Adam or AdamW, a schedule, weight averaging)
// follows the backward pass of the whole batch, so each weight is read once per batch.
// Inference uses the running statistics and, when weight averaging is on, the averaged
// weights; its int8 path folds each batch norm into its convolution (convnet_int8.hpp).
//
// Every buffer - weights, gradients, optimizer moments, averaged weights, the batch's
// activations and their gradients, the int8 copy - comes from one arena reserved by the
// constructor; forward, train_batch, refresh_int8 and copy_weights_from allocate nothing.
// Single-threaded and deterministic: the same seed and the same samples give the same bits.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "firmware_like/nn/convnet/convnet_arch.hpp"
#include "firmware_like/nn/cpu_features.hpp"
#include "firmware_like/nn/optimizer.hpp"
#include "firmware_like/nn/weights_file.hpp"

namespace bcnav::fw::nn {

enum class Loss : std::uint8_t { kMse, kBce };  // on the sigmoid outputs; BCE takes soft targets
const char* to_string(Loss loss);
std::optional<Loss> parse_loss(std::string_view text);

struct ConvNetOptions {
  std::uint64_t seed = 1;  // He-uniform initialisation
  Isa isa = best_isa();
  int batch = 32;  // the largest batch train_batch takes
  OptimizerConfig optimizer{};
  Loss loss = Loss::kMse;
  // Per output, a factor on its term of the loss (empty: all 1; else arch.out values, each
  // finite and >= 0): outputs the input cannot inform, such as cells behind a camera, can be
  // given less say in what the network learns. The returned loss stays the plain mean.
  std::vector<float> output_weights{};
  float bn_momentum = 0.1f;     // running statistics: r <- (1 - m) r + m batch
  int calibration_window = 16;  // int8 activation ranges: max over this many recent frames
};

class ConvNet {
 public:
  ConvNet(const ConvNetArch& arch, const ConvNetOptions& options);
  ~ConvNet();
  ConvNet(const ConvNet&) = delete;
  ConvNet& operator=(const ConvNet&) = delete;

  const ConvNetArch& arch() const;
  const ConvNetOptions& options() const;

  // Inference on one RGB8 frame (in x in x 3, packed rows): out gets arch().out sigmoid
  // outputs. Uses the running normalization statistics and the averaged weights (if on). Also
  // records activation ranges for the int8 copy.
  void forward(std::span<const std::uint8_t> rgb, std::span<float> out);
  void forward_int8(std::span<const std::uint8_t> rgb, std::span<float> out);

  // One minibatch update on n samples (1 <= n <= batch): rgb holds n frames back to back,
  // target n x out values. Returns the batch's mean MSE before the update.
  float train_batch(std::span<const std::uint8_t> rgb, std::span<const float> target, int n);

  void refresh_int8();
  // Same arch only: the inference weights (averaged if on), normalization statistics and
  // calibration. false and nothing copied when the shapes differ.
  bool copy_weights_from(const ConvNet& other);

  // The weights file holds the whole training state (weights, averaged weights, running
  // statistics, the optimizer's moments and step count), so a chain of runs continues where the
  // last stopped. load() leaves the network unchanged on any error.
  std::optional<WeightsError> save(const std::string& path) const;
  std::optional<WeightsError> load(const std::string& path);

  std::uint64_t train_steps() const;  // optimizer updates since initialisation
  Isa isa() const;
  std::size_t arena_bytes() const;
  std::span<float> params();  // the trained weights (ConvNetLayout order), for tests
  std::span<const float> inference_params() const;

 private:
  struct Storage;
  std::unique_ptr<Storage> s_;
};

}  // namespace bcnav::fw::nn
