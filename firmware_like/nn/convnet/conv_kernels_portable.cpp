// The fast ConvNet kernels for any CPU: conv_kernels_impl.inl over GCC vectors of 4 floats
// (SSE2 on x86-64, NEON on ARM), compiled with the project's default flags. Without FMA a
// multiply-add is a multiply and an add, so the tiles leave a register for the product.
#include <algorithm>
#include <cstddef>
#include <cstring>

#include "firmware_like/nn/convnet/conv_kernels.hpp"

namespace bcnav::fw::nn {
namespace {

struct V {
  using T = float __attribute__((vector_size(16)));
  static constexpr int W = 4;
  static T zero() { return T{0.0f, 0.0f, 0.0f, 0.0f}; }
  static T set1(float f) { return T{f, f, f, f}; }
  static T load(const float* p) {
    T t;
    std::memcpy(&t, p, sizeof t);
    return t;
  }
  static void store(float* p, T t) { std::memcpy(p, &t, sizeof t); }
  static T fma(T a, T b, T c) { return a * b + c; }
  static T add(T a, T b) { return a + b; }
};

// 16 xmm registers: 12 accumulators (3 x 16 channels), the loaded vectors and the broadcast;
// measured faster than 4 x 8 and 6 x 8 (fewer broadcasts per multiply-add, and SSE2 broadcasts
// cost a load and a shuffle).
constexpr int kFwdPixels = 3, kFwdVectors = 4;
constexpr int kFwd3Pixels = 3, kFwd3Vectors = 4;
constexpr int kBdPixels = 3, kBdVectors = 4;
constexpr int kBwRows = 3, kBwVectors = 4;
constexpr int kSmallPixels = 2;  // 4 or 16 pixels (L4 and L5 of conv_arch): 2 x 16 channels
constexpr int kBw3Vectors = 4;

#include "firmware_like/nn/convnet/conv_kernels_impl.inl"

}  // namespace

const ConvKernels& conv_kernels_portable() {
  static const ConvKernels k{"portable", forward, backward_data, backward_weights};
  return k;
}

#if !BCNAV_NN_X86
const ConvKernels& conv_kernels_avx2() {
  return conv_kernels_portable();
}
#endif

}  // namespace bcnav::fw::nn
