// The network's architecture as a compile-time value: every shape and buffer size of a network
// follows from one Arch, so a Network<Arch> can size all its storage before it starts.
//
//   input  in_h x in_w x 3 (RGB, floats in [0,1]; int8: pixel - 128)
//   conv1  3x3 valid, conv1 filters, ReLU, maxpool 2x2 (floor)
//   conv2  3x3 valid, conv2 filters, ReLU, maxpool 2x2 (floor)
//   dense1 flatten -> dense units, ReLU if dense_relu, dropout while training if dropout > 0
//   dense2 dense -> out, sigmoid
//
// Tensors are HWC (channels innermost). Conv weights are [ky][kx][ci][co], dense weights
// [out][in] with `in` the HWC flattening of the pooled conv2 output.
#pragma once

#include <cstddef>
#include <cstdint>

namespace bcnav::fw::nn {

struct Arch {
  int in_h = 256;
  int in_w = 256;
  int in_c = 3;
  int conv1 = 32;
  int conv2 = 32;
  int dense = 128;
  bool dense_relu = true;
  float dropout = 0.0f;  // drop probability of dense1's outputs while training; 0 = none
  int out = 8;

  // Derived shapes.
  constexpr int c1_h() const { return in_h - 2; }  // conv1 output (before pooling)
  constexpr int c1_w() const { return in_w - 2; }
  constexpr int p1_h() const { return c1_h() / 2; }  // pool1 output = conv2 input
  constexpr int p1_w() const { return c1_w() / 2; }
  constexpr int c2_h() const { return p1_h() - 2; }
  constexpr int c2_w() const { return p1_w() - 2; }
  constexpr int p2_h() const { return c2_h() / 2; }
  constexpr int p2_w() const { return c2_w() / 2; }
  constexpr std::size_t flat() const { return std::size_t(p2_h()) * p2_w() * conv2; }

  constexpr std::size_t input_size() const { return std::size_t(in_h) * in_w * in_c; }
  constexpr std::size_t c1_size() const { return std::size_t(c1_h()) * c1_w() * conv1; }
  constexpr std::size_t p1_size() const { return std::size_t(p1_h()) * p1_w() * conv1; }
  constexpr std::size_t c2_size() const { return std::size_t(c2_h()) * c2_w() * conv2; }

  // Multiply-accumulates of one forward pass (a FLOP is half of one).
  constexpr double forward_macs() const {
    return double(c1_h()) * c1_w() * conv1 * 9 * in_c +
           double(c2_h()) * c2_w() * conv2 * 9 * conv1 + double(flat()) * dense +
           double(dense) * out;
  }

  friend constexpr bool operator==(const Arch&, const Arch&) = default;
};

// The paper's network: conv 32, conv 32, dense 128 with ReLU, sigmoid output of d.
constexpr Arch paper_arch(int d) {
  return Arch{256, 256, 3, 32, 32, 128, true, 0.0f, d};
}
// The authors' code: second conv has 64 filters; dense 128 without activation, dropout 0.5.
constexpr Arch authors_arch(int d) {
  return Arch{256, 256, 3, 32, 64, 128, false, 0.5f, d};
}
// An extra, smaller configuration: the paper's layers on a 128x128 input.
constexpr Arch small_arch(int d) {
  return Arch{128, 128, 3, 32, 32, 128, true, 0.0f, d};
}

// Where each parameter tensor lives inside the one contiguous parameter block (in floats).
// Every tensor starts on a 64-byte boundary so kernels may use aligned vector loads; the same
// layout is used for the weights, their momentum, and the gradient buffers.
struct ParamLayout {
  static constexpr std::size_t kAlign = 16;  // floats
  static constexpr std::size_t up(std::size_t n) { return (n + kAlign - 1) / kAlign * kAlign; }

  // One parameter tensor: where it starts and how many values it has (without padding).
  struct Tensor {
    const char* name;
    std::size_t at, n;
  };

  std::size_t conv1_w, conv1_b, conv2_w, conv2_b, dense1_w, dense1_b, dense2_w, dense2_b, total;
  Tensor tensors[8];   // the eight above, in this order: the weights file's payload order
  std::size_t values;  // sum of the tensors' n: the number of trainable values

  static constexpr ParamLayout of(const Arch& a) {
    ParamLayout l{};
    std::size_t at = 0;
    int next = 0;
    auto take = [&](const char* name, std::size_t n) {
      const std::size_t here = at;
      l.tensors[next++] = Tensor{name, here, n};
      l.values += n;
      at += up(n);
      return here;
    };
    l.conv1_w = take("conv1_w", std::size_t(9) * a.in_c * a.conv1);
    l.conv1_b = take("conv1_b", std::size_t(a.conv1));
    l.conv2_w = take("conv2_w", std::size_t(9) * a.conv1 * a.conv2);
    l.conv2_b = take("conv2_b", std::size_t(a.conv2));
    l.dense1_w = take("dense1_w", a.flat() * a.dense);
    l.dense1_b = take("dense1_b", std::size_t(a.dense));
    l.dense2_w = take("dense2_w", std::size_t(a.dense) * a.out);
    l.dense2_b = take("dense2_b", std::size_t(a.out));
    l.total = at;
    return l;
  }
};

// Number of trainable values (without the alignment padding of ParamLayout).
constexpr std::size_t parameter_count(const Arch& a) {
  return ParamLayout::of(a).values;
}

static_assert(paper_arch(8).flat() == 62 * 62 * 32);
static_assert(authors_arch(8).flat() == 62 * 62 * 64);
static_assert(parameter_count(paper_arch(8)) == 15756328);

}  // namespace bcnav::fw::nn
