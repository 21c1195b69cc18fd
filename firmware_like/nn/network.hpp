// The CNN of one Arch: float master weights trained online with SGD, and an int8 copy for
// inference refreshed from them.
//
// All storage - weights, momentum, the activations kept for the backward pass, gradients,
// the int8 copy and scratch - is reserved by the constructor in one arena sized from the Arch
// and written once there (so no page is first touched later). After construction, forward(),
// train(), refresh_int8() and the weight hand-over perform no heap allocation.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "firmware_like/nn/arch.hpp"
#include "firmware_like/nn/arena.hpp"
#include "firmware_like/nn/cpu_features.hpp"
#include "firmware_like/nn/int8/int8_network.hpp"
#include "firmware_like/nn/kernels/float_kernels.hpp"
#include "firmware_like/nn/thread_pool.hpp"
#include "firmware_like/nn/weights_file.hpp"

namespace bcnav::fw::nn {

struct TrainOptions {
  float learning_rate = 0.001f;
  float momentum = 0.9f;  // Nesterov momentum (the only kind: the fused kernels implement it)
  int passes = 2;         // SGD steps per training sample ("two turns of back-propagation")
};

struct NetworkOptions {
  std::uint64_t seed = 1;  // Glorot-uniform initialisation and dropout masks
  int threads = 1;         // 1 = the calling thread only
  Isa isa = best_isa();
  TrainOptions train{};
  int calibration_window = 16;  // int8 activation ranges: max over this many recent frames
};

template <Arch A>
class Network {
 public:
  static constexpr Arch kArch = A;
  static constexpr ParamLayout kLayout = ParamLayout::of(A);

  explicit Network(const NetworkOptions& options = {});
  ~Network();
  Network(const Network&) = delete;
  Network& operator=(const Network&) = delete;

  // Float inference on an RGB8 image (in_h x in_w x 3 bytes, row-major): out gets A.out sigmoid
  // outputs. No dropout. Also records activation ranges for int8 calibration.
  void forward(std::span<const std::uint8_t> rgb, std::span<float> out);

  // int8 inference with the copy made by the last refresh_int8().
  void forward_int8(std::span<const std::uint8_t> rgb, std::span<float> out);

  // One online training sample: options.train.passes SGD steps on (rgb, target), each a
  // forward (with dropout if the Arch has it), backward and Nesterov update. Returns the MSE
  // of the first pass (the loss before this sample changed the weights).
  float train(std::span<const std::uint8_t> rgb, std::span<const float> target);

  // One SGD step (forward, backward, update); returns its MSE before the update.
  float train_step(std::span<const std::uint8_t> rgb, std::span<const float> target);

  // Requantize the int8 copy from the float master weights and the calibrated ranges.
  void refresh_int8();

  // The float master weights in ParamLayout order (kLayout.total floats). Writable for loading
  // and for tests; call refresh_int8() after changing them.
  std::span<float> params();
  std::span<const float> params() const;
  // Momentum buffer, same layout.
  std::span<float> momentum();

  // Copies weights (not momentum) from another network of the same Arch: the hand-over from a
  // learner to an inference network. No allocation.
  void copy_weights_from(const Network& other);

  // Weights files (weights_file.hpp). load() leaves the network unchanged on any error and
  // zeroes the momentum on success (a loaded network starts a fresh optimiser state).
  std::optional<WeightsError> save(const std::string& path) const;
  std::optional<WeightsError> load(const std::string& path);

  // Re-initialise weights (Glorot uniform from seed), zero momentum and calibration.
  void initialize(std::uint64_t seed);

  const Int8Network<A>& int8() const;
  const ActivationRanges& activation_ranges() const;
  int threads() const;
  Isa isa() const;                    // the kernels in use (the asked-for ISA if the CPU has it)
  std::uint64_t train_steps() const;  // SGD steps since initialisation

 private:
  struct Storage;
  std::unique_ptr<Storage> s_;
};

// The configurations built into the library (others can be instantiated by including
// network_impl.hpp).
extern template class Network<paper_arch(8)>;
extern template class Network<paper_arch(12)>;
extern template class Network<paper_arch(24)>;
extern template class Network<authors_arch(8)>;
extern template class Network<authors_arch(12)>;
extern template class Network<authors_arch(24)>;
extern template class Network<small_arch(8)>;
extern template class Network<small_arch(12)>;
extern template class Network<small_arch(24)>;

}  // namespace bcnav::fw::nn
