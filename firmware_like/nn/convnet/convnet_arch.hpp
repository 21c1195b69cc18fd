// The shape of a ConvNet: a stack of 3x3 stride-2 convolutions, each followed by batch
// normalization and ReLU, then a small dense head and a sigmoid output per cell.
//
//   input   in x in x 3 (RGB8, normalized: (pixel/255 - 0.5) / 0.25)
//   conv l  3x3, stride 2, padding 1, channels[l] filters, no bias; batch norm; ReLU
//   flatten the last feature map (it keeps where in the image a wall is: left, centre, right)
//   dense   flat -> head units, ReLU (head = 0: no hidden layer)
//   dense   -> out, sigmoid
//
// Unlike Arch (arch.hpp, the paper's two-layer network as a compile-time value), a ConvNetArch
// is a run-time value: the network sizes its one arena from it when it is made, and nothing is
// allocated after that. Each stride-2 layer halves the map (rounding up), so a 64-pixel input
// through five layers ends in a 2 x 2 map. Tensors are HWC; conv weights [ky][kx][ci][co];
// dense weights [in][out] (so the batched kernels stream rows of outputs).
#pragma once

#include <array>
#include <cstddef>
#include <string>

namespace bcnav::fw::nn {

inline constexpr int kMaxConvLayers = 6;
inline constexpr int kMaxOutputs = 24;

struct ConvNetArch {
  int in = 64;     // input width = height, pixels
  int layers = 5;  // conv layers, 1..kMaxConvLayers
  std::array<int, kMaxConvLayers> channels{32, 32, 64, 64, 128, 0};
  int head = 64;  // hidden dense units; 0 = the flattened map goes straight to the outputs
  int out = 8;    // cells

  constexpr int map(int layer) const {  // output width = height of conv `layer`
    int s = in;
    for (int l = 0; l <= layer; ++l) s = (s + 1) / 2;
    return s;
  }
  constexpr int in_c(int layer) const { return layer == 0 ? 3 : channels[layer - 1]; }
  constexpr std::size_t input_size() const { return std::size_t(in) * in * 3; }
  constexpr std::size_t flat() const {
    return std::size_t(map(layers - 1)) * map(layers - 1) * channels[layers - 1];
  }
  constexpr int head_out() const { return head > 0 ? head : out; }

  friend constexpr bool operator==(const ConvNetArch&, const ConvNetArch&) = default;
};

// The built-in ConvNet: five layers of 32-32-64-64-128 filters at a 64-pixel input, a head of
// 64 (about 0.17 M weights). Chosen by measurement, see docs/nn.md.
constexpr ConvNetArch conv_arch(int out, int in = 64) {
  ConvNetArch a;
  a.in = in;
  a.out = out;
  return a;
}

// Empty when the shape can be built, else what is wrong with it.
std::string check(const ConvNetArch& a);
// "conv(64px, 32-32-64-64-128, head 64, out 8)"
std::string describe(const ConvNetArch& a);

// Where each parameter tensor lives in the one parameter block (floats, each tensor on a
// 16-float boundary). The same layout serves the weights, their gradients, the optimizer's
// moments and the averaged weights.
struct ConvNetLayout {
  struct Tensor {
    std::size_t at = 0, n = 0;
    bool decay = false;  // weight decay applies (conv and dense weights; not norms or biases)
  };
  std::array<Tensor, kMaxConvLayers> conv_w{}, bn_gamma{}, bn_beta{};
  Tensor head_w{}, head_b{}, out_w{}, out_b{};
  std::size_t total = 0;   // floats, padding included
  std::size_t values = 0;  // trainable values
  static ConvNetLayout of(const ConvNetArch& a);
};

}  // namespace bcnav::fw::nn
