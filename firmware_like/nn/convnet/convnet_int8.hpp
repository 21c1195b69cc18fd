// The ConvNet's int8 inference copy, in TensorFlow Lite's post-training scheme (as the paper
// network's, nn/int8/quantize.hpp): each batch norm folded into its convolution (per-channel
// scale into the weights, shift into the bias), per-output-channel symmetric int8 weights, per
// tensor int8 activations after ReLU (zero point -128, scale = calibrated max / 255), int32
// accumulators requantized in fixed point. The input normalization (p / 255 - 0.5) / 0.25 is
// exact in integers: x = (2p - 255) / 127.5. The outputs are dequantized and the sigmoid is
// applied in float.
//
// Plain loops only (no vector kernels yet): this is the reference of the ConvNet's int8 path.
// Its buffers come from the network's arena (attach); forward allocates nothing.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "firmware_like/nn/convnet/convnet_arch.hpp"

namespace bcnav::fw::nn {

class ConvNetInt8 {
 public:
  explicit ConvNetInt8(const ConvNetArch& arch);
  static std::size_t arena_bytes(const ConvNetArch& arch);
  void attach(std::span<std::byte> memory);

  // From the inference weights w (ConvNetLayout), the folded normalization (per channel of
  // every layer, starting at bn_at[l]) and the calibrated maxima of each layer's output and of
  // the head (ranges[layers]).
  void refresh(const ConvNetLayout& L, const float* w, const float* bn_scale, const float* bn_shift,
               const std::size_t* bn_at, const float* ranges);
  void forward(std::span<const std::uint8_t> rgb, std::span<float> out) const;

 private:
  struct Layer {
    std::int8_t* w = nullptr;  // [ky][kx][ci][co] (conv) or [in][out] (dense)
    std::int32_t* bias = nullptr;
    std::int32_t* mult = nullptr;
    std::int32_t* shift = nullptr;
    float* wscale = nullptr;   // per output: dequantizing the last layer
    std::int32_t zero_in = 0;  // subtracted from each input value (-128, or 0 for the image)
    float scale_out = 1.0f;
  };
  ConvNetArch a_;
  Layer conv_[kMaxConvLayers]{};
  Layer head_{}, out_{};
  float in_scale_out_ = 1.0f;  // the scale of the top layer's input
  float* out_bias_ = nullptr;
  std::int8_t* buf_[2]{};
  std::int32_t* image_ = nullptr;  // 2p - 255
};

}  // namespace bcnav::fw::nn
