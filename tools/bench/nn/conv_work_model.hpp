// How much work the ConvNet's measured operations do, from its ConvNetArch, so a time can be
// turned into GFLOP/s and set against the machine's peak (the ConvNet's counterpart of
// work_model.hpp, which is for the paper's compile-time Arch).
//
// Multiply-accumulates (1 MAC = 2 FLOP) of one sample's forward pass, per layer:
//   conv l  map(l)^2 * channels[l] * 9 * in_c(l)     (3x3 stride 2, every tap counted, also the
//                                                     zero padding's, as a dense kernel does)
//   head    flat * head          out  head_out * out
// Batch norm, ReLU, the sigmoid, the loss and the optimizer (a few FLOP per value or parameter)
// are not counted as FLOP.
//
// One training sample = forward + backward: every layer's weight gradient (as many MACs as its
// forward) and every layer's input gradient except conv 1's (the image's gradient is not
// needed), so train MACs per sample = 3 x forward - conv1, as for the paper network.
#pragma once

#include <array>

#include "firmware_like/nn/convnet/convnet_arch.hpp"

namespace bcnav::tools::bench {

struct ConvWorkModel {
  std::array<double, fw::nn::kMaxConvLayers> conv_macs{};  // per layer, one sample
  double head_macs = 0, out_macs = 0;
  double forward_macs = 0, train_macs = 0;  // per sample

  double forward_flop() const { return 2 * forward_macs; }
  double train_flop() const { return 2 * train_macs; }  // per sample

  static constexpr ConvWorkModel of(const fw::nn::ConvNetArch& a) {
    ConvWorkModel w;
    for (int l = 0; l < a.layers; ++l) {
      w.conv_macs[l] = double(a.map(l)) * a.map(l) * a.channels[l] * 9 * a.in_c(l);
      w.forward_macs += w.conv_macs[l];
    }
    const double flat = double(a.flat());
    w.head_macs = a.head > 0 ? flat * a.head : 0;
    w.out_macs = double(a.head > 0 ? a.head : flat) * a.out;
    w.forward_macs += w.head_macs + w.out_macs;
    w.train_macs = 3 * w.forward_macs - w.conv_macs[0];
    return w;
  }
};

// conv_arch(8): 32x32x32x9x3 + 16x16x32x9x32 + 8x8x64x9x32 + 4x4x64x9x64 + 2x2x128x9x64
// + 512x64 + 64x8.
static_assert(ConvWorkModel::of(fw::nn::conv_arch(8)).forward_macs ==
              884736.0 + 2359296.0 + 1179648.0 + 589824.0 + 294912.0 + 32768.0 + 512.0);

}  // namespace bcnav::tools::bench
