#include "firmware_like/nn/convnet/convnet_arch.hpp"

#include <algorithm>

namespace bcnav::fw::nn {

std::string check(const ConvNetArch& a) {
  if (a.in < 8 || a.in > 256)
    return "input size must be 8 to 256 pixels, not " + std::to_string(a.in);
  if (a.layers < 1 || a.layers > kMaxConvLayers) {
    return "conv layers must be 1 to " + std::to_string(kMaxConvLayers);
  }
  for (int l = 0; l < a.layers; ++l) {
    const int c = a.channels[l];
    if (c < 16 || c > 512 || c % 16 != 0) {
      return "conv layer " + std::to_string(l + 1) + " has " + std::to_string(c) +
             " filters: 16 to 512, a multiple of 16";
    }
  }
  if (a.head < 0 || a.head > 1024) return "head units must be 0 to 1024";
  if (a.out < 1 || a.out > kMaxOutputs)
    return "outputs must be 1 to " + std::to_string(kMaxOutputs);
  return {};
}

std::string describe(const ConvNetArch& a) {
  std::string s = "conv(" + std::to_string(a.in) + "px, ";
  for (int l = 0; l < std::min(a.layers, kMaxConvLayers); ++l) {
    if (l > 0) s += '-';
    s += std::to_string(a.channels[l]);
  }
  s += ", head " + std::to_string(a.head) + ", out " + std::to_string(a.out) + ")";
  return s;
}

ConvNetLayout ConvNetLayout::of(const ConvNetArch& a) {
  constexpr std::size_t kAlign = 16;
  ConvNetLayout l;
  std::size_t at = 0;
  auto take = [&](std::size_t n, bool decay) {
    Tensor t{at, n, decay};
    at += (n + kAlign - 1) / kAlign * kAlign;
    l.values += n;
    return t;
  };
  for (int i = 0; i < a.layers; ++i) {
    const auto c = static_cast<std::size_t>(a.channels[i]);
    l.conv_w[i] = take(9 * static_cast<std::size_t>(a.in_c(i)) * c, true);
    l.bn_gamma[i] = take(c, false);
    l.bn_beta[i] = take(c, false);
  }
  const auto head = static_cast<std::size_t>(a.head);
  const auto out = static_cast<std::size_t>(a.out);
  if (a.head > 0) {
    l.head_w = take(a.flat() * head, true);
    l.head_b = take(head, false);
    l.out_w = take(head * out, true);
  } else {
    l.out_w = take(a.flat() * out, true);
  }
  l.out_b = take(out, false);
  l.total = at;
  return l;
}

}  // namespace bcnav::fw::nn
