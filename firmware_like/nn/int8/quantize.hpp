// The scalar arithmetic of TensorFlow Lite's int8 post-training quantization, used by the
// int8 network's refresh (to derive parameters) and by its reference forward pass
// (int8_reference.cpp). The kernels (int8_kernels_impl.inl for AVX2 and AVX-512,
// int8_kernels_portable.cpp) reimplement exactly the same integer functions lane by lane.
//
//   real value r  ~  scale * (q - zero_point),  q int8
//
// Weights: symmetric per output channel, q in [-127, 127], zero point 0, scale = absmax / 127.
// Activations: per tensor, asymmetric, q in [-128, 127] (TFLite's ChooseQuantizationParams).
// Requantization of an int32 accumulator by a real multiplier M = s_in * s_w / s_out is done in
// fixed point: M = m * 2^shift with m in [2^30, 2^31) (a Q31 value in [0.5, 1)), and
//   MultiplyByQuantizedMultiplier(x) = RoundingDivideByPOT(SRDHM(x << max(shift, 0), m),
//                                                         max(-shift, 0))
// with gemmlowp's SaturatingRoundingDoublingHighMul (SRDHM) and RoundingDivideByPOT. Two
// deviations from TFLite, both only where TFLite's code has signed overflow (undefined): the
// left shift saturates to int32, and the clamp to [act_min, act_max] is applied before the
// output zero point is added (clamp(v, lo - z, hi - z) + z, the same value whenever v + z does
// not overflow).
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

namespace bcnav::fw::nn {

inline constexpr std::int32_t kInt32Min = std::numeric_limits<std::int32_t>::min();
inline constexpr std::int32_t kInt32Max = std::numeric_limits<std::int32_t>::max();

// Accumulation is modulo 2^32, like the vector instructions (vpdpbusd, vpaddd) the fast
// kernels use; a well-scaled network never gets near the wrap, but the paths agree even then.
inline std::int32_t wrap_add(std::int32_t a, std::int32_t b) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) + static_cast<std::uint32_t>(b));
}
inline std::int32_t wrap_to_int32(std::int64_t v) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(static_cast<std::uint64_t>(v)));
}

// gemmlowp SaturatingRoundingDoublingHighMul: round(a * b / 2^31) with ties rounded up (the
// nudge 1 - 2^30 of a negative product followed by truncation toward zero makes -x.5 go to
// -x), saturating the single overflow case a == b == INT32_MIN.
inline std::int32_t saturating_rounding_doubling_high_mul(std::int32_t a, std::int32_t b) {
  if (a == kInt32Min && b == kInt32Min) return kInt32Max;
  const std::int64_t ab = std::int64_t(a) * std::int64_t(b);
  const std::int64_t nudge = ab >= 0 ? (std::int64_t(1) << 30) : (1 - (std::int64_t(1) << 30));
  return static_cast<std::int32_t>((ab + nudge) / (std::int64_t(1) << 31));
}

// gemmlowp RoundingDivideByPOT: x / 2^exponent rounded to nearest, ties away from zero;
// exponent in [0, 31].
inline std::int32_t rounding_divide_by_pot(std::int32_t x, int exponent) {
  const std::int32_t mask = static_cast<std::int32_t>((std::int64_t(1) << exponent) - 1);
  const std::int32_t remainder = x & mask;
  const std::int32_t threshold = (mask >> 1) + (x < 0 ? 1 : 0);
  return (x >> exponent) + (remainder > threshold ? 1 : 0);
}

// x << shift saturated to the int32 range (shift in [0, 31]).
inline std::int32_t saturating_left_shift(std::int32_t x, int shift) {
  const std::int64_t v = std::int64_t(x) * (std::int64_t(1) << shift);
  if (v > kInt32Max) return kInt32Max;
  if (v < kInt32Min) return kInt32Min;
  return static_cast<std::int32_t>(v);
}

// TFLite MultiplyByQuantizedMultiplier (shift > 0: left shift, shift < 0: right shift).
inline std::int32_t multiply_by_quantized_multiplier(std::int32_t x, std::int32_t multiplier,
                                                     int shift) {
  const int left = shift > 0 ? shift : 0;
  const int right = shift > 0 ? 0 : -shift;
  return rounding_divide_by_pot(
      saturating_rounding_doubling_high_mul(saturating_left_shift(x, left), multiplier), right);
}

struct QuantizedMultiplier {
  std::int32_t multiplier = 0;  // Q31, in [2^30, 2^31) unless the real multiplier is 0
  int shift = 0;                // in [-31, 30]
};

// TFLite QuantizeMultiplier: real = multiplier * 2^(shift - 31). Multipliers below 2^-32 become
// 0; multipliers of 2^31 and more (never seen with sane ranges) saturate at the largest one.
inline QuantizedMultiplier quantize_multiplier(double real) {
  if (!(real > 0.0)) return {};
  int exponent = 0;
  const double fraction = std::frexp(real, &exponent);  // in [0.5, 1)
  auto q = static_cast<std::int64_t>(std::round(fraction * double(std::int64_t(1) << 31)));
  if (q == (std::int64_t(1) << 31)) {
    q /= 2;
    ++exponent;
  }
  if (exponent < -31) return {};
  if (exponent > 30) return {kInt32Max, 30};
  return {static_cast<std::int32_t>(q), exponent};
}

// The requantization of one accumulator to an int8 output: multiply, clamp to [lo, hi]
// (the activation range, e.g. [zero_point, 127] for a fused ReLU), add the zero point.
inline std::int8_t requantize(std::int32_t acc, QuantizedMultiplier m, std::int32_t zero_point,
                              std::int32_t lo, std::int32_t hi) {
  std::int32_t v = multiply_by_quantized_multiplier(acc, m.multiplier, m.shift);
  const std::int32_t lo_v = lo - zero_point;
  const std::int32_t hi_v = hi - zero_point;
  v = v < lo_v ? lo_v : v;
  v = v > hi_v ? hi_v : v;
  return static_cast<std::int8_t>(v + zero_point);
}

struct TensorQuant {
  float scale = 1.0f;
  std::int32_t zero_point = 0;
};

// TFLite ChooseQuantizationParams for int8 [-128, 127]: the range is widened to include 0, and
// the zero point is nudged to an integer so 0.0 is exactly representable. An empty or
// non-finite range gives [0, 1] (or [min, min + 1]), so scales are never 0.
inline TensorQuant choose_activation_quant(float min, float max) {
  double rmin = std::isfinite(min) ? (min < 0.f ? min : 0.0) : 0.0;
  double rmax = std::isfinite(max) ? (max > 0.f ? max : 0.0) : 0.0;
  if (rmax - rmin < 1e-8) rmax = rmin + 1.0;
  constexpr double qmin = -128.0, qmax = 127.0;
  const double scale = (rmax - rmin) / (qmax - qmin);
  const double zp_from_min = qmin - rmin / scale;
  const double zp_from_max = qmax - rmax / scale;
  const double err_min = std::abs(qmin) + std::abs(rmin / scale);
  const double err_max = std::abs(qmax) + std::abs(rmax / scale);
  const double zp_real = err_min < err_max ? zp_from_min : zp_from_max;
  double zp = std::round(zp_real);
  zp = zp < qmin ? qmin : (zp > qmax ? qmax : zp);
  return {static_cast<float>(scale), static_cast<std::int32_t>(zp)};
}

inline std::int8_t quantize_activation(float x, TensorQuant q) {
  float v = std::round(x / q.scale) + static_cast<float>(q.zero_point);
  if (!(v >= -128.f)) v = -128.f;  // also NaN
  if (v > 127.f) v = 127.f;
  return static_cast<std::int8_t>(v);
}

inline float dequantize(std::int32_t q, TensorQuant t) {
  return t.scale * static_cast<float>(q - t.zero_point);
}

// Per-channel symmetric weight scale; an all-zero channel gets scale 1 (its weights are 0).
inline float weight_scale(float absmax) {
  return absmax > 0.f && std::isfinite(absmax) ? absmax / 127.f : 1.0f;
}

// round(w / scale) computed as round(w * (1 / scale)) like TFLite, ties away from zero,
// clamped to [-127, 127] (a NaN weight becomes -127).
inline std::int8_t quantize_weight(float w, float inv_scale) {
  float v = w * inv_scale;
  if (!(v >= -127.f)) v = -127.f;
  if (v > 127.f) v = 127.f;
  return static_cast<std::int8_t>(std::round(v));
}

// A bias in the accumulator's units (s_in * s_w), clamped to the int32 range.
inline std::int32_t quantize_bias(float b, double acc_scale) {
  double v = std::round(double(b) / acc_scale);
  if (!(v >= -2147483648.0)) v = -2147483648.0;
  if (v > 2147483647.0) v = 2147483647.0;
  return static_cast<std::int32_t>(v);
}

}  // namespace bcnav::fw::nn
