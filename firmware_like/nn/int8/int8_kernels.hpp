// The int8 kernels of the fast path as a table of functions per instruction set (portable C++,
// AVX2, AVX-512 VNNI), like the float kernels' (nn/kernels/float_kernels.hpp). Internal to
// bcnav_nn_int8 (and its tests); Int8Network picks a table by its Isa. Every table computes
// bit-identical results, equal to Int8Network's forward_reference() (int8_reference.cpp): they
// differ only in speed.
//
// Activations reach the kernels "biased": u = q + 128 as uint8, the unsigned operand of
// vpdpbusd. The kernels compute sum(u * w) + bias; the caller has folded the input zero point
// z into the bias: sum((q - z) * w) = sum(u * w) - (128 + z) * sum(w).
//
// This header is included by the ISA-specific files, compiled with -mavx2 / -mavx512*: it
// declares only plain structs and functions (no inline functions or templates that such a file
// could emit out of line with its instruction set).
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware_like/nn/cpu_features.hpp"

namespace bcnav::fw::nn::int8k {

// Per output channel requantization, in the form the vector code uses (channel count padded
// to a multiple of 16). For a multiplier m * 2^shift: lshift = max(shift, 0), rshift =
// max(-shift, 0), mask = 2^rshift - 1, half = mask >> 1 (RoundingDivideByPOT's threshold for
// x >= 0).
struct Requant {
  const std::int32_t* mult = nullptr;
  const std::int32_t* lshift = nullptr;
  const std::int32_t* rshift = nullptr;
  const std::int32_t* mask = nullptr;
  const std::int32_t* half = nullptr;
  std::int32_t lo = 0;  // activation range minus the zero point (clamp before adding it)
  std::int32_t hi = 0;
  std::int32_t zero_point = 0;
};

// 3x3 valid convolution (stride 1) + 2x2 max pooling (floor) + requantization, fused: the int32
// accumulators of each 2x2 window are pooled first and only the maximum is requantized (the
// requantization is monotone non-decreasing, so this equals pooling the requantized outputs).
//
// Input: u8 HWC, in_h x in_w x in_c, readable up to 3 bytes past its end (the K dimension is
// read in groups of 4 bytes; weights of the overhang are 0). Per kernel row ky, the 3*in_c
// contiguous bytes of (kx, ci) form `groups` = ceil(3*in_c/4) groups of 4.
struct ConvPool {
  const std::uint8_t* in = nullptr;
  int in_w = 0;
  int in_c = 0;
  int groups = 0;  // per kernel row
  int out_c = 0;   // a multiple of 16
  int pooled_w = 0;
  // VNNI layout [ky][group][out_c/16][16 channels][4 bytes].
  const std::int8_t* w_vnni = nullptr;
  // AVX2 layout [ky][group][out_c/8][2][8 channels][2] int16: pair 0 holds bytes (0, 2) of the
  // group, pair 1 bytes (1, 3).
  const std::int16_t* w_avx2 = nullptr;
  const std::int32_t* bias = nullptr;  // out_c, zero point correction folded in
  Requant rq;
  std::int8_t* out_q = nullptr;   // pooled_h x pooled_w x out_c int8
  std::uint8_t* out_u = nullptr;  // the same + 128 (next layer's input)
};

struct Int8Kernels {
  const char* name;

  // ConvPool for pooled rows [row_begin, row_end).
  void (*conv3x3_pool)(const ConvPool& a, int row_begin, int row_end);

  // acc[o] = bias[o] + sum_{i < k_pad} x[i] * w[o * k_pad + i] (mod 2^32) for o in
  // [row_begin, row_end); k_pad a multiple of 64, x and w 64-byte aligned.
  void (*dense_u8s8)(int k_pad, const std::uint8_t* x, const std::int8_t* w,
                     const std::int32_t* bias, std::int32_t* acc, int row_begin, int row_end);

  // out[i] = requantize(acc[i]) with the parameters of channel i % channels, for i < n;
  // channels and n multiples of 16. (The conv kernels inline the same code; exposed for tests.)
  void (*requantize)(const std::int32_t* acc, int n, int channels, const Requant& rq,
                     std::int8_t* out);

  // Weight quantization of rows [row_begin, row_end) of a k-column float matrix:
  //   q[o * k_pad + i] = round_half_away(clamp(w[o * k + i] * inv_scale[o], -127, 127)),
  // zero for i in [k, k_pad); row_sum[o] = sum_i q. Exact: every table gives the same bytes.
  void (*quantize_rows)(int k, int k_pad, const float* w, const float* inv_scale, std::int8_t* q,
                        std::int32_t* row_sum, int row_begin, int row_end);
};

// The table for supported_isa(isa): `isa`, or the best ISA below it that this CPU runs.
const Int8Kernels& int8_kernels(Isa isa);

// One per file: int8_kernels_portable.cpp, int8_kernels_avx2.cpp and int8_kernels_avx512.cpp
// (those two: int8_kernels_impl.inl, written once). Where the x86 files are not built
// (BCNAV_NN_X86 0) the AVX2 and AVX-512 tables are the portable one.
const Int8Kernels& int8_kernels_portable();
const Int8Kernels& int8_kernels_avx2();    // requires avx2_supported()
const Int8Kernels& int8_kernels_avx512();  // requires avx512_supported()

}  // namespace bcnav::fw::nn::int8k
