// The AVX2 + FMA float kernels (compiled with -mavx2 -mfma; called only when avx2_supported()).
// 8 floats per register, 16 registers: conv tiles of 2 rows x 6 pixels x 8 channels.
// Everything ISA-specific has internal linkage (anonymous namespace).
#include <immintrin.h>

#include <algorithm>
#include <cassert>
#include <cstddef>
#include <type_traits>

#include "firmware_like/nn/kernels/float_kernels.hpp"

namespace bcnav::fw::nn {
namespace {

alignas(32) constexpr int kMaskTable[16] = {-1, -1, -1, -1, -1, -1, -1, -1, 0, 0, 0, 0, 0, 0, 0, 0};

struct V {
  using T = __m256;
  static constexpr int W = 8;
  static __m256i mask(int n) {
    return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(kMaskTable + 8 - n));
  }
  static T zero() { return _mm256_setzero_ps(); }
  static T set1(float f) { return _mm256_set1_ps(f); }
  static T load(const float* p) { return _mm256_loadu_ps(p); }
  static void store(float* p, T t) { _mm256_storeu_ps(p, t); }
  static T load_n(const float* p, int n) { return _mm256_maskload_ps(p, mask(n)); }
  static void store_n(float* p, T t, int n) { _mm256_maskstore_ps(p, mask(n), t); }
  static T fma(T a, T b, T c) { return _mm256_fmadd_ps(a, b, c); }
  static T mul(T a, T b) { return _mm256_mul_ps(a, b); }
  static T add(T a, T b) { return _mm256_add_ps(a, b); }
  static T sub(T a, T b) { return _mm256_sub_ps(a, b); }
  static T max(T a, T b) { return _mm256_max_ps(a, b); }
  static T abs(T a) { return _mm256_andnot_ps(_mm256_set1_ps(-0.0f), a); }
  static float hsum(T a) {
    __m128 s = _mm_add_ps(_mm256_castps256_ps128(a), _mm256_extractf128_ps(a, 1));
    s = _mm_add_ps(s, _mm_movehl_ps(s, s));
    s = _mm_add_ss(s, _mm_shuffle_ps(s, s, 1));
    return _mm_cvtss_f32(s);
  }
  static float hmax(T a) {
    __m128 s = _mm_max_ps(_mm256_castps256_ps128(a), _mm256_extractf128_ps(a, 1));
    s = _mm_max_ps(s, _mm_movehl_ps(s, s));
    s = _mm_max_ss(s, _mm_shuffle_ps(s, s, 1));
    return _mm_cvtss_f32(s);
  }
  static void prefetch(const float* p) {
    _mm_prefetch(reinterpret_cast<const char*>(p), _MM_HINT_T0);
  }
  // The gradient g of a 2x2 window goes to its first maximum if that is > 0; 0 elsewhere.
  static void pool_backward(T a, T b, T c, T d, T g, T& da, T& db, T& dc, T& dd) {
    const T m = _mm256_max_ps(_mm256_max_ps(a, b), _mm256_max_ps(c, d));
    const T pos = _mm256_cmp_ps(m, _mm256_setzero_ps(), _CMP_GT_OQ);
    const T ma = _mm256_and_ps(pos, _mm256_cmp_ps(a, m, _CMP_EQ_OQ));
    T taken = ma;
    const T mb = _mm256_andnot_ps(taken, _mm256_and_ps(pos, _mm256_cmp_ps(b, m, _CMP_EQ_OQ)));
    taken = _mm256_or_ps(taken, mb);
    const T mc = _mm256_andnot_ps(taken, _mm256_and_ps(pos, _mm256_cmp_ps(c, m, _CMP_EQ_OQ)));
    taken = _mm256_or_ps(taken, mc);
    const T md = _mm256_andnot_ps(taken, pos);
    da = _mm256_and_ps(ma, g);
    db = _mm256_and_ps(mb, g);
    dc = _mm256_and_ps(mc, g);
    dd = _mm256_and_ps(md, g);
  }
};

constexpr int kConvNV = 1;
constexpr int kConvAcc = 12;
constexpr int kDenseRows = 8;
constexpr int kBwNV = 1;
constexpr int kBwK = 4;
constexpr int kBdNV = 1;
constexpr int kBdPC = 12;

#include "firmware_like/nn/kernels/simd_impl.inl"

constexpr FloatKernels kAvx2 = make_kernels("avx2");

}  // namespace

const FloatKernels& float_kernels_avx2() {
  return kAvx2;
}

}  // namespace bcnav::fw::nn
