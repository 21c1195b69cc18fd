// Int8Engine: the refresh (quantization of the float master weights and the calibrated
// ranges into the arena) and the fast forward pass through the kernel table of its Isa. The
// plain-loop forward_reference() is in int8_reference.cpp.
#include "firmware_like/nn/int8/int8_network.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "firmware_like/nn/int8/int8_kernels.hpp"
#include "firmware_like/nn/int8/int8_requant_arrays.hpp"

namespace bcnav::fw::nn {
namespace {

using int8k::Int8Kernels;
using int8k::Requant;

const Int8Kernels& kernels_of(const void* p) {
  return *static_cast<const Int8Kernels*>(p);
}

float sigmoid(float v) {
  return 1.0f / (1.0f + std::exp(-v));
}

Requant make_requant(const RqArrays& r, TensorQuant out, bool relu) {
  Requant rq;
  rq.mult = r.mult;
  rq.lshift = r.lshift;
  rq.rshift = r.rshift;
  rq.mask = r.mask;
  rq.half = r.half;
  rq.lo = (relu ? out.zero_point : -128) - out.zero_point;
  rq.hi = 127 - out.zero_point;
  rq.zero_point = out.zero_point;
  return rq;
}

// Quantizes a conv layer ([ky][kx][ci][co] floats): plain and packed int8 weights, TFLite and
// folded biases, requantization parameters.
void quantize_conv(int in_c, int out_c, int groups, const float* w, const float* b, double s_in,
                   std::int32_t z_in, double s_out, std::int8_t* plain, std::int8_t* vnni,
                   std::int16_t* avx2, std::int32_t* bias, std::int32_t* bias_folded,
                   const RqArrays& rq) {
  const int k = 9 * in_c;
  for (int co = 0; co < out_c; ++co) {
    float absmax = 0.f;
    for (int i = 0; i < k; ++i) {
      const float v = std::fabs(w[std::size_t(i) * out_c + co]);
      absmax = v > absmax ? v : absmax;
    }
    const float s_w = weight_scale(absmax);
    const float inv = 1.0f / s_w;
    std::int64_t sum = 0;
    for (int i = 0; i < k; ++i) {
      const std::size_t idx = std::size_t(i) * out_c + co;
      plain[idx] = quantize_weight(w[idx], inv);
      sum += plain[idx];
    }
    const double acc_scale = s_in * double(s_w);
    bias[co] = quantize_bias(b[co], acc_scale);
    bias_folded[co] = wrap_to_int32(std::int64_t(bias[co]) - (128 + std::int64_t(z_in)) * sum);
    rq.set(co, quantize_multiplier(acc_scale / s_out));
  }
  // Packed layouts: per kernel row ky the 3 * in_c bytes (kx, ci) in groups of 4.
  const int row = 3 * in_c;
  for (int ky = 0; ky < 3; ++ky) {
    for (int g = 0; g < groups; ++g) {
      for (int co = 0; co < out_c; ++co) {
        for (int e = 0; e < 4; ++e) {
          const int kk = 4 * g + e;
          const std::int8_t v =
              kk < row ? plain[(std::size_t(ky) * row + kk) * out_c + co] : std::int8_t{0};
          const std::size_t s = std::size_t(ky) * groups + g;
          vnni[(s * out_c + co) * 4 + e] = v;
          const int pair = e & 1, e2 = e >> 1;
          avx2[((s * (out_c / 8) + co / 8) * 2 + pair) * 16 + (co % 8) * 2 + e2] = v;
        }
      }
    }
  }
}

}  // namespace

Int8Engine::Int8Engine(const Arch& arch, std::span<std::byte> arena, Isa isa)
    : a_(arch),
      l_(Int8Layout::of(arch)),
      base_(arena.data()),
      isa_(supported_isa(isa)),
      kernels_(&int8k::int8_kernels(isa)) {
  if (arena.size() < l_.total) throw std::invalid_argument("Int8Network: arena too small");
  if (reinterpret_cast<std::uintptr_t>(arena.data()) % 64 != 0) {
    throw std::invalid_argument("Int8Network: arena not 64-byte aligned");
  }
  if (a_.conv1 % 16 != 0 || a_.conv2 % 16 != 0 || a_.conv1 > 1024 || a_.conv2 > 1024) {
    throw std::invalid_argument("Int8Network: conv filters must be multiples of 16, <= 1024");
  }
  // Zero everything: paddings stay 0 for good, and every page is touched here, not later.
  std::memset(base_, 0, l_.total);
  q1_ = choose_activation_quant(0.f, 1.f);
  q2_ = q1_;
  qh_ = q1_;
}

const char* Int8Engine::kernels_name() const {
  return kernels_of(kernels_).name;
}

std::span<const std::int8_t> Int8Engine::p1() const {
  return {at<std::int8_t>(l_.p1q), a_.p1_size()};
}
std::span<const std::int8_t> Int8Engine::p2() const {
  return {at<std::int8_t>(l_.p2q), a_.flat()};
}
std::span<const std::int8_t> Int8Engine::h() const {
  return {at<std::int8_t>(l_.hq), std::size_t(a_.dense)};
}
std::span<const std::int32_t> Int8Engine::logits() const {
  return {at<std::int32_t>(l_.logits), std::size_t(a_.out)};
}
float Int8Engine::logit_scale(int o) const {
  return at<float>(l_.s4)[o];
}
std::span<const std::int8_t> Int8Engine::dense1_row(int o) const {
  return {at<std::int8_t>(l_.w3) + std::size_t(o) * l_.k3_pad, a_.flat()};
}
float Int8Engine::dense1_scale(int o) const {
  return 1.0f / at<float>(l_.inv3)[o];
}

void Int8Engine::refresh(std::span<const float> params, const ActivationRanges& ranges,
                         const float* dense1_absmax, ThreadPool& pool) {
  const ParamLayout pl = ParamLayout::of(a_);
  if (params.size() < pl.total) throw std::invalid_argument("Int8Network::refresh: params");
  const float* p = params.data();
  const TensorQuant q0 = input_quant();
  q1_ = choose_activation_quant(0.f, ranges.p1_max);
  q2_ = choose_activation_quant(0.f, ranges.p2_max);
  qh_ = a_.dense_relu ? choose_activation_quant(0.f, ranges.h_max)
                      : choose_activation_quant(ranges.h_min, ranges.h_max);

  quantize_conv(a_.in_c, a_.conv1, l_.g1, p + pl.conv1_w, p + pl.conv1_b, q0.scale, q0.zero_point,
                q1_.scale, at<std::int8_t>(l_.w1_plain), at<std::int8_t>(l_.w1_vnni),
                at<std::int16_t>(l_.w1_avx2), at<std::int32_t>(l_.b1), at<std::int32_t>(l_.b1f),
                RqArrays::at(at<std::int32_t>(l_.rq1), a_.conv1));
  quantize_conv(a_.conv1, a_.conv2, l_.g2, p + pl.conv2_w, p + pl.conv2_b, q1_.scale,
                q1_.zero_point, q2_.scale, at<std::int8_t>(l_.w2_plain),
                at<std::int8_t>(l_.w2_vnni), at<std::int16_t>(l_.w2_avx2), at<std::int32_t>(l_.b2),
                at<std::int32_t>(l_.b2f), RqArrays::at(at<std::int32_t>(l_.rq2), a_.conv2));

  // dense1: the 63 MB pass, split by rows over the pool.
  const int k3 = static_cast<int>(a_.flat());
  const int d = a_.dense;
  float* absmax = at<float>(l_.absmax3);
  float* inv = at<float>(l_.inv3);
  std::int32_t* rowsum = at<std::int32_t>(l_.rowsum3);
  const Int8Kernels& k = kernels_of(kernels_);
  const float* w3 = p + pl.dense1_w;
  const int parts = pool.threads() < d ? pool.threads() : d;
  pool.run(parts, [&](int t) {
    const Range r = split(Range{0, d}, t, parts);
    if (dense1_absmax != nullptr) {
      for (int o = r.begin; o < r.end; ++o) absmax[o] = dense1_absmax[o];
    } else {
      // Row by row: the quantization pass then reads the row again from the cache.
      const FloatKernels& fk = float_kernels_for(isa_);
      for (int o = r.begin; o < r.end; ++o)
        absmax[o] = fk.max_abs(w3 + std::size_t(o) * k3, Range{0, k3});
    }
    for (int o = r.begin; o < r.end; ++o) inv[o] = 1.0f / weight_scale(absmax[o]);
    if (dense1_absmax != nullptr) {
      k.quantize_rows(k3, static_cast<int>(l_.k3_pad), w3, inv, at<std::int8_t>(l_.w3), rowsum,
                      r.begin, r.end);
    } else {
      for (int o = r.begin; o < r.end; ++o) {
        k.quantize_rows(k3, static_cast<int>(l_.k3_pad), w3, inv, at<std::int8_t>(l_.w3), rowsum, o,
                        o + 1);
      }
    }
  });
  std::int32_t* b3 = at<std::int32_t>(l_.b3);
  std::int32_t* b3f = at<std::int32_t>(l_.b3f);
  std::int32_t* rq3 = at<std::int32_t>(l_.rq3);
  for (int o = 0; o < d; ++o) {
    const double acc_scale = double(q2_.scale) * double(weight_scale(absmax[o]));
    b3[o] = quantize_bias(p[pl.dense1_b + o], acc_scale);
    b3f[o] = wrap_to_int32(std::int64_t(b3[o]) - (128 + std::int64_t(q2_.zero_point)) * rowsum[o]);
    const QuantizedMultiplier m = quantize_multiplier(acc_scale / qh_.scale);
    rq3[2 * o] = m.multiplier;
    rq3[2 * o + 1] = m.shift;
  }

  // dense2: small, scalar.
  std::int8_t* w4 = at<std::int8_t>(l_.w4);
  std::int32_t* b4 = at<std::int32_t>(l_.b4);
  std::int32_t* b4f = at<std::int32_t>(l_.b4f);
  float* s4 = at<float>(l_.s4);
  for (int o = 0; o < a_.out; ++o) {
    const float* row = p + pl.dense2_w + std::size_t(o) * d;
    float m = 0.f;
    for (int i = 0; i < d; ++i) {
      const float v = std::fabs(row[i]);
      m = v > m ? v : m;
    }
    const float s_w = weight_scale(m);
    const float inv4 = 1.0f / s_w;
    std::int64_t sum = 0;
    for (int i = 0; i < d; ++i) {
      const std::int8_t q = quantize_weight(row[i], inv4);
      w4[std::size_t(o) * l_.k4_pad + i] = q;
      sum += q;
    }
    const double acc_scale = double(qh_.scale) * double(s_w);
    b4[o] = quantize_bias(p[pl.dense2_b + o], acc_scale);
    b4f[o] = wrap_to_int32(std::int64_t(b4[o]) - (128 + std::int64_t(qh_.zero_point)) * sum);
    s4[o] = static_cast<float>(acc_scale);
  }
}

// h from dense1's accumulators (shared by both paths: scalar).
void Int8Engine::dense_outputs() {
  const std::int32_t* acc3 = at<std::int32_t>(l_.acc3);
  const std::int32_t* rq3 = at<std::int32_t>(l_.rq3);
  std::int8_t* hq = at<std::int8_t>(l_.hq);
  std::uint8_t* hu = at<std::uint8_t>(l_.hu);
  const std::int32_t lo = a_.dense_relu ? qh_.zero_point : -128;
  for (int o = 0; o < a_.dense; ++o) {
    hq[o] = requantize(acc3[o], {rq3[2 * o], rq3[2 * o + 1]}, qh_.zero_point, lo, 127);
    hu[o] = static_cast<std::uint8_t>(hq[o] + 128);
  }
}

// The sigmoid of the dequantized logits (shared by both paths).
void Int8Engine::sigmoid_outputs(std::span<float> out) const {
  const std::int32_t* logits = at<std::int32_t>(l_.logits);
  const float* s4 = at<float>(l_.s4);
  for (int o = 0; o < a_.out; ++o) out[o] = sigmoid(static_cast<float>(logits[o]) * s4[o]);
}

void Int8Engine::forward(std::span<const std::uint8_t> rgb, std::span<float> out,
                         ThreadPool& pool) {
  if (rgb.size() < a_.input_size() || out.size() < std::size_t(a_.out)) {
    throw std::invalid_argument("Int8Network::forward: sizes");
  }
  const Int8Kernels& k = kernels_of(kernels_);
  // Into the arena's input buffer rather than read in place: it has the 64 bytes of slack the
  // conv1 kernels' 4-byte K groups read past the last pixel.
  std::memcpy(at<std::uint8_t>(l_.input), rgb.data(), a_.input_size());

  int8k::ConvPool c1;
  c1.in = at<std::uint8_t>(l_.input);
  c1.in_w = a_.in_w;
  c1.in_c = a_.in_c;
  c1.groups = l_.g1;
  c1.out_c = a_.conv1;
  c1.pooled_w = a_.p1_w();
  c1.w_vnni = at<std::int8_t>(l_.w1_vnni);
  c1.w_avx2 = at<std::int16_t>(l_.w1_avx2);
  c1.bias = at<std::int32_t>(l_.b1f);
  c1.rq = make_requant(RqArrays::at(at<std::int32_t>(l_.rq1), a_.conv1), q1_, true);
  c1.out_q = at<std::int8_t>(l_.p1q);
  c1.out_u = at<std::uint8_t>(l_.p1u);

  int8k::ConvPool c2;
  c2.in = at<std::uint8_t>(l_.p1u);
  c2.in_w = a_.p1_w();
  c2.in_c = a_.conv1;
  c2.groups = l_.g2;
  c2.out_c = a_.conv2;
  c2.pooled_w = a_.p2_w();
  c2.w_vnni = at<std::int8_t>(l_.w2_vnni);
  c2.w_avx2 = at<std::int16_t>(l_.w2_avx2);
  c2.bias = at<std::int32_t>(l_.b2f);
  c2.rq = make_requant(RqArrays::at(at<std::int32_t>(l_.rq2), a_.conv2), q2_, true);
  c2.out_q = at<std::int8_t>(l_.p2q);
  c2.out_u = at<std::uint8_t>(l_.p2u);

  const int n = pool.threads();
  {
    const int parts = n < a_.p1_h() ? n : a_.p1_h();
    pool.run(parts, [&](int t) {
      const Range r = split(Range{0, a_.p1_h()}, t, parts);
      k.conv3x3_pool(c1, r.begin, r.end);
    });
  }
  {
    const int parts = n < a_.p2_h() ? n : a_.p2_h();
    pool.run(parts, [&](int t) {
      const Range r = split(Range{0, a_.p2_h()}, t, parts);
      k.conv3x3_pool(c2, r.begin, r.end);
    });
  }
  {
    const int parts = n < a_.dense ? n : a_.dense;
    pool.run(parts, [&](int t) {
      const Range r = split(Range{0, a_.dense}, t, parts);
      k.dense_u8s8(static_cast<int>(l_.k3_pad), at<std::uint8_t>(l_.p2u), at<std::int8_t>(l_.w3),
                   at<std::int32_t>(l_.b3f), at<std::int32_t>(l_.acc3), r.begin, r.end);
    });
  }
  dense_outputs();
  k.dense_u8s8(static_cast<int>(l_.k4_pad), at<std::uint8_t>(l_.hu), at<std::int8_t>(l_.w4),
               at<std::int32_t>(l_.b4f), at<std::int32_t>(l_.logits), 0, a_.out);
  sigmoid_outputs(out);
}

}  // namespace bcnav::fw::nn
