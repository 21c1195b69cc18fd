// The AVX-512 float kernels (compiled with -mavx512f/bw/vl/dq/vnni -mfma; called only when
// avx512_supported()). 16 floats per register; conv tiles of 2 rows x 6 pixels x 32 channels
// (24 zmm accumulators). Everything ISA-specific has internal linkage (anonymous namespace).
// GCC 12's avx512fintrin.h builds _mm512_undefined_ps() as a self-initialised variable, which
// -Wmaybe-uninitialized (or -Wuninitialized, for _mm512_max_ps) reports once it is inlined:
// false positives in the system header.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif
#include <immintrin.h>

#include <algorithm>
#include <cassert>
#include <cstddef>
#include <type_traits>

#include "firmware_like/nn/kernels/float_kernels.hpp"

namespace bcnav::fw::nn {
namespace {

struct V {
  using T = __m512;
  static constexpr int W = 16;
  static __mmask16 mask(int n) { return static_cast<__mmask16>((1u << n) - 1u); }
  static T zero() { return _mm512_setzero_ps(); }
  static T set1(float f) { return _mm512_set1_ps(f); }
  static T load(const float* p) { return _mm512_loadu_ps(p); }
  static void store(float* p, T t) { _mm512_storeu_ps(p, t); }
  static T load_n(const float* p, int n) { return _mm512_maskz_loadu_ps(mask(n), p); }
  static void store_n(float* p, T t, int n) { _mm512_mask_storeu_ps(p, mask(n), t); }
  static T fma(T a, T b, T c) { return _mm512_fmadd_ps(a, b, c); }
  static T mul(T a, T b) { return _mm512_mul_ps(a, b); }
  static T add(T a, T b) { return _mm512_add_ps(a, b); }
  static T sub(T a, T b) { return _mm512_sub_ps(a, b); }
  static T max(T a, T b) { return _mm512_max_ps(a, b); }
  static T abs(T a) { return _mm512_abs_ps(a); }
  static float hsum(T a) { return _mm512_reduce_add_ps(a); }
  static float hmax(T a) { return _mm512_reduce_max_ps(a); }
  static void prefetch(const float* p) {
    _mm_prefetch(reinterpret_cast<const char*>(p), _MM_HINT_T0);
  }
  // The gradient g of a 2x2 window goes to its first maximum if that is > 0; 0 elsewhere.
  static void pool_backward(T a, T b, T c, T d, T g, T& da, T& db, T& dc, T& dd) {
    const T m = _mm512_max_ps(_mm512_max_ps(a, b), _mm512_max_ps(c, d));
    const __mmask16 pos = _mm512_cmp_ps_mask(m, _mm512_setzero_ps(), _CMP_GT_OQ);
    const __mmask16 ma = _mm512_kand(pos, _mm512_cmp_ps_mask(a, m, _CMP_EQ_OQ));
    __mmask16 taken = ma;
    const __mmask16 mb =
        _mm512_kandn(taken, _mm512_kand(pos, _mm512_cmp_ps_mask(b, m, _CMP_EQ_OQ)));
    taken = _mm512_kor(taken, mb);
    const __mmask16 mc =
        _mm512_kandn(taken, _mm512_kand(pos, _mm512_cmp_ps_mask(c, m, _CMP_EQ_OQ)));
    taken = _mm512_kor(taken, mc);
    const __mmask16 md = _mm512_kandn(taken, pos);
    da = _mm512_maskz_mov_ps(ma, g);
    db = _mm512_maskz_mov_ps(mb, g);
    dc = _mm512_maskz_mov_ps(mc, g);
    dd = _mm512_maskz_mov_ps(md, g);
  }
};

constexpr int kConvNV = 2;
constexpr int kConvAcc = 24;
constexpr int kDenseRows = 8;
constexpr int kBwNV = 2;
constexpr int kBwK = 4;
constexpr int kBdNV = 2;
constexpr int kBdPC = 12;

#include "firmware_like/nn/kernels/simd_impl.inl"

constexpr FloatKernels kAvx512 = make_kernels("avx512");

}  // namespace

const FloatKernels& float_kernels_avx512() {
  return kAvx512;
}

}  // namespace bcnav::fw::nn
