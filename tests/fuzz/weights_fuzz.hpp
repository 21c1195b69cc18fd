// The networks whose weights files the weights fuzzers load (weights_fuzz.cpp) and whose valid
// files seed them (fuzz_corpus_seeds.cpp): small, so that a seed file is a few hundred bytes
// and an input of the fuzzer's default size can be a whole valid file.
#pragma once

#include <cstddef>

#include "firmware_like/nn/arch.hpp"
#include "firmware_like/nn/convnet/convnet_arch.hpp"

namespace bcnav::test {

// The paper's network on a 10 x 10 grey input: conv 2 -> pool -> conv 2 -> pool -> 2 -> 1.
inline constexpr fw::nn::Arch kFuzzPaperArch{10, 10, 1, 2, 2, 2, true, 0.0f, 1};

// A ConvNet of one layer of 2 channels on 4 x 4 pixels, straight to 2 outputs.
inline fw::nn::ConvNetArch fuzz_conv_arch() {
  fw::nn::ConvNetArch a;
  a.in = 4;
  a.layers = 1;
  a.channels = {2, 0, 0, 0, 0, 0};
  a.head = 0;
  a.out = 2;
  return a;
}

// The normalization channels of a ConvNet file: one per filter of every layer.
inline std::size_t norm_channels(const fw::nn::ConvNetArch& a) {
  std::size_t n = 0;
  for (int l = 0; l < a.layers; ++l) n += static_cast<std::size_t>(a.channels[l]);
  return n;
}

}  // namespace bcnav::test
