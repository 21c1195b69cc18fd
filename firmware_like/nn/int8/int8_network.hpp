// The int8 copy of the CNN for inference: TensorFlow Lite style post-training quantization of
// the float master weights, refreshed after every training update.
//
// Scheme (TFLite int8, see quantize.hpp for the arithmetic):
//   - weights int8, symmetric, one scale per output channel / dense row (absmax / 127), zp 0;
//   - activations int8 with a per-tensor scale and zero point from calibrated float ranges.
//     The input is scale 1/255, zero point -128 (q = pixel - 128 exactly);
//   - biases int32 = round(b / (s_in * s_w[c])), int32 accumulators (modulo 2^32, like the
//     vector instructions), requantization by a fixed-point multiplier and shift
//     (MultiplyByQuantizedMultiplier), plus the output zero point, clamped; ReLU is fused as
//     the clamp at the output zero point;
//   - max pooling on int8 directly: it commutes with the monotone requantization, so a conv
//     and its pooled output share the pooled tensor's quantization parameters (calibrated on
//     the pooled float tensor). The fast kernels pool the int32 accumulators and requantize
//     only the maxima - the same values;
//   - dense2 (the logits) is not requantized: its int32 accumulators are dequantized straight
//     to float (acc * s_h * s_w[o]) and the sigmoid is applied in float.
//
// Two forward paths: forward_reference() (int8_reference.cpp: plain loops over the TFLite
// integer definition: conv -> requantize -> pool) and forward() (the fused kernels of the Isa,
// int8_kernels.hpp: AVX-512 VNNI, AVX2 or portable C++, written once in int8_kernels_impl.inl),
// which agree bit for bit, whatever the thread count.
//
// All storage (int8 weights in plain and packed layouts, int32 biases, multipliers, activation
// buffers) lives in a caller-owned arena; nothing is allocated after construction.
//
// Limits: conv1 and conv2 filter counts must be multiples of 16 (the vector width in channels).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "firmware_like/nn/arch.hpp"
#include "firmware_like/nn/cpu_features.hpp"
#include "firmware_like/nn/int8/quantize.hpp"
#include "firmware_like/nn/thread_pool.hpp"

namespace bcnav::fw::nn {

// Calibrated float ranges of the tensors the int8 path quantizes (filled by the float
// network's forward passes).
struct ActivationRanges {
  float p1_max = 0.f;              // pool1 output (post-ReLU, so min is 0)
  float p2_max = 0.f;              // pool2 output = dense1 input (post-ReLU)
  float h_min = 0.f, h_max = 0.f;  // dense1 output (after ReLU if arch.dense_relu)
};

// Where everything of an Int8Network lives in its arena (bytes, each 64-byte aligned).
struct Int8Layout {
  static constexpr std::size_t kAlign = 64;
  static constexpr std::size_t up(std::size_t n) { return (n + kAlign - 1) / kAlign * kAlign; }

  int g1 = 0, g2 = 0;      // 4-byte K groups per kernel row of conv1, conv2: ceil(3 * in_c / 4)
  std::size_t k3_pad = 0;  // dense1 row length padded to 64 (the flattened pool2 output)
  std::size_t k4_pad = 0;  // dense2 row length padded to 64

  // int8 weights: plain [ky][kx][ci][co] (reference), VNNI and AVX2 packed (fast), dense
  // rows [out][k_pad] (both).
  std::size_t w1_plain, w1_vnni, w1_avx2, w2_plain, w2_vnni, w2_avx2, w3, w4;
  // int32 biases: TFLite's (reference) and with the input zero point folded in (fast).
  std::size_t b1, b1f, b2, b2f, b3, b3f, b4, b4f;
  // Requantization: conv1, conv2 (5 int32 arrays each: mult, lshift, rshift, mask, half),
  // dense1 (int32 multiplier, int32 shift per row).
  std::size_t rq1, rq2, rq3;
  // Floats: dense1 per-row absmax and 1/scale, dense2 per-row output scale.
  std::size_t absmax3, inv3, s4;
  std::size_t rowsum3;  // int32 sums of the quantized dense1 rows
  // Activations.
  std::size_t input, c1, p1q, p1u, c2, p2q, p2u, hq, hu, acc3, logits;
  std::size_t total;

  static constexpr Int8Layout of(const Arch& a) {
    Int8Layout l{};
    l.g1 = (3 * a.in_c + 3) / 4;
    l.g2 = (3 * a.conv1 + 3) / 4;
    l.k3_pad = (a.flat() + 63) / 64 * 64;
    l.k4_pad = (std::size_t(a.dense) + 63) / 64 * 64;
    std::size_t at = 0;
    auto take = [&at](std::size_t bytes) {
      const std::size_t here = at;
      at += up(bytes);
      return here;
    };
    const auto c1 = std::size_t(a.conv1), c2 = std::size_t(a.conv2);
    const auto d = std::size_t(a.dense), o = std::size_t(a.out);
    l.w1_plain = take(9 * std::size_t(a.in_c) * c1);
    l.w1_vnni = take(3 * std::size_t(l.g1) * c1 * 4);
    l.w1_avx2 = take(3 * std::size_t(l.g1) * c1 * 4 * 2);
    l.w2_plain = take(9 * c1 * c2);
    l.w2_vnni = take(3 * std::size_t(l.g2) * c2 * 4);
    l.w2_avx2 = take(3 * std::size_t(l.g2) * c2 * 4 * 2);
    l.w3 = take(d * l.k3_pad);
    l.w4 = take(o * l.k4_pad);
    l.b1 = take(4 * c1);
    l.b1f = take(4 * c1);
    l.b2 = take(4 * c2);
    l.b2f = take(4 * c2);
    l.b3 = take(4 * d);
    l.b3f = take(4 * d);
    l.b4 = take(4 * o);
    l.b4f = take(4 * o);
    l.rq1 = take(5 * 4 * c1);
    l.rq2 = take(5 * 4 * c2);
    l.rq3 = take(2 * 4 * d);
    l.absmax3 = take(4 * d);
    l.inv3 = take(4 * d);
    l.s4 = take(4 * o);
    l.rowsum3 = take(4 * d);
    l.input = take(a.input_size() + 64);  // + overhang of the 4-byte K groups
    l.c1 = take(a.c1_size());
    l.p1q = take(a.p1_size());
    l.p1u = take(a.p1_size() + 64);
    l.c2 = take(a.c2_size());
    l.p2q = take(a.flat());
    l.p2u = take(l.k3_pad + 64);
    l.hq = take(d);
    l.hu = take(l.k4_pad + 64);
    l.acc3 = take(4 * d);
    l.logits = take(4 * o);
    l.total = at;
    return l;
  }
};

// The non-template engine behind Int8Network<A> (the Arch as a run-time value).
class Int8Engine {
 public:
  Int8Engine(const Arch& arch, std::span<std::byte> arena, Isa isa);

  void refresh(std::span<const float> params, const ActivationRanges& ranges,
               const float* dense1_absmax, ThreadPool& pool);
  void forward(std::span<const std::uint8_t> rgb, std::span<float> out, ThreadPool& pool);
  void forward_reference(std::span<const std::uint8_t> rgb, std::span<float> out);

  Isa isa() const { return isa_; }
  const char* kernels_name() const;
  // Quantized tensors of the last forward (either path).
  std::span<const std::int8_t> p1() const;
  std::span<const std::int8_t> p2() const;
  std::span<const std::int8_t> h() const;
  std::span<const std::int32_t> logits() const;
  // Quantization parameters of the last refresh.
  TensorQuant input_quant() const { return {1.0f / 255.0f, -128}; }
  TensorQuant p1_quant() const { return q1_; }
  TensorQuant p2_quant() const { return q2_; }
  TensorQuant h_quant() const { return qh_; }
  // Float scale of logit o's accumulator (s_h * s_w[o]).
  float logit_scale(int o) const;
  // Row o of dense1's int8 weights (flat() values) and its weight scale.
  std::span<const std::int8_t> dense1_row(int o) const;
  float dense1_scale(int o) const;

 private:
  template <class T>
  T* at(std::size_t offset) const {
    return reinterpret_cast<T*>(base_ + offset);
  }
  void dense_outputs();                              // hq, hu from acc3
  void sigmoid_outputs(std::span<float> out) const;  // out from logits

  Arch a_;
  Int8Layout l_;
  std::byte* base_;
  Isa isa_;
  const void* kernels_;
  TensorQuant q1_{}, q2_{}, qh_{};
};

template <Arch A>
class Int8Network {
 public:
  static constexpr Arch kArch = A;
  static constexpr Int8Layout kLayout = Int8Layout::of(A);
  static constexpr std::size_t kArenaBytes = kLayout.total;
  static_assert(A.conv1 % 16 == 0 && A.conv2 % 16 == 0,
                "the int8 path needs conv filter counts that are multiples of 16");
  static_assert(A.in_c >= 1 && A.dense >= 1 && A.out >= 1 && A.p2_h() >= 1 && A.p2_w() >= 1);

  // arena: 64-byte aligned, at least kArenaBytes, owned by the caller (zeroed here).
  Int8Network(std::span<std::byte> arena, Isa isa) : e_(A, arena, isa) {}

  // Requantize from the float master params (ParamLayout::of(A).total floats) and the ranges.
  // dense1_absmax (A.dense floats, per-row max |w| of dense1) may be null: then computed here.
  void refresh(std::span<const float> params, const ActivationRanges& ranges,
               const float* dense1_absmax, ThreadPool& pool) {
    e_.refresh(params, ranges, dense1_absmax, pool);
  }
  // A.out sigmoid outputs of an RGB8 image (A.input_size() bytes).
  void forward(std::span<const std::uint8_t> rgb, std::span<float> out, ThreadPool& pool) {
    e_.forward(rgb, out, pool);
  }
  void forward_reference(std::span<const std::uint8_t> rgb, std::span<float> out) {
    e_.forward_reference(rgb, out);
  }

  Isa isa() const { return e_.isa(); }  // the ISA actually used (capped by the CPU)
  const char* kernels_name() const { return e_.kernels_name(); }
  std::span<const std::int8_t> p1() const { return e_.p1(); }           // [p1_h][p1_w][conv1]
  std::span<const std::int8_t> p2() const { return e_.p2(); }           // [p2_h][p2_w][conv2]
  std::span<const std::int8_t> h() const { return e_.h(); }             // [dense]
  std::span<const std::int32_t> logits() const { return e_.logits(); }  // [out] accumulators
  TensorQuant input_quant() const { return e_.input_quant(); }
  TensorQuant p1_quant() const { return e_.p1_quant(); }
  TensorQuant p2_quant() const { return e_.p2_quant(); }
  TensorQuant h_quant() const { return e_.h_quant(); }
  float logit_scale(int o) const { return e_.logit_scale(o); }
  std::span<const std::int8_t> dense1_row(int o) const { return e_.dense1_row(o); }
  float dense1_scale(int o) const { return e_.dense1_scale(o); }

 private:
  Int8Engine e_;
};

}  // namespace bcnav::fw::nn
