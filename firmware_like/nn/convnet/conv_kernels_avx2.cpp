// The fast ConvNet kernels compiled for AVX2 + FMA (this file only gets -mavx2 -mfma):
// conv_kernels_impl.inl over __m256, 8 floats per register and fused multiply-adds. The network
// calls them only after cpuid said the CPU has both (conv_kernels_for).
#include <immintrin.h>

#include <algorithm>
#include <cstddef>

#include "firmware_like/nn/convnet/conv_kernels.hpp"

namespace bcnav::fw::nn {
namespace {

struct V {
  using T = __m256;
  static constexpr int W = 8;
  static T zero() { return _mm256_setzero_ps(); }
  static T set1(float f) { return _mm256_set1_ps(f); }
  static T load(const float* p) { return _mm256_loadu_ps(p); }
  static void store(float* p, T t) { _mm256_storeu_ps(p, t); }
  static T fma(T a, T b, T c) { return _mm256_fmadd_ps(a, b, c); }
  static T add(T a, T b) { return _mm256_add_ps(a, b); }
};

// 16 ymm registers: 12 accumulators (enough to cover the FMA latency of two units), the loaded
// vectors and the broadcast.
constexpr int kFwdPixels = 6, kFwdVectors = 2;
constexpr int kFwd3Pixels = 3, kFwd3Vectors = 4;  // 3 input channels: all 32 filters at once
constexpr int kBdPixels = 6, kBdVectors = 2;
constexpr int kBwRows = 6, kBwVectors = 2;
constexpr int kSmallPixels = 4;  // 4 or 16 pixels: L4 and L5 of conv_arch
constexpr int kBw3Vectors = 4;

#include "firmware_like/nn/convnet/conv_kernels_impl.inl"

}  // namespace

const ConvKernels& conv_kernels_avx2() {
  static const ConvKernels k{"avx2", forward, backward_data, backward_weights};
  return k;
}

}  // namespace bcnav::fw::nn
