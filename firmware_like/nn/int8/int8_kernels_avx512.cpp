// The AVX-512 VNNI int8 kernels: int8_kernels_impl.inl over 16-lane zmm operations (compiled
// with -mavx512f -mavx512bw -mavx512vl -mavx512dq -mavx512vnni; called only when
// avx512_supported()). The u8 x s8 products are vpdpbusd. Everything but the table getter is
// in an anonymous namespace and no std templates or inline library functions are used, so no
// AVX-512 code can leak into other translation units through a shared (COMDAT) symbol.
// GCC 12 reports its own _mm*_undefined_*() placeholders (`__m512i __Y = __Y;`) inside the
// intrinsics as uninitialized once they are inlined at -O3: a false positive of the headers.
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>

#include <cstddef>
#include <cstdint>

#include "firmware_like/nn/int8/int8_kernels.hpp"

namespace bcnav::fw::nn::int8k {
namespace {

struct V {
  static constexpr int kLanes = 16;
  using Acc = __m512i;
  using Mask = __mmask16;

  static __mmask16 first(int n) { return static_cast<__mmask16>((1u << n) - 1u); }

  static Acc zero() { return _mm512_setzero_si512(); }
  static Acc set1(std::int32_t v) { return _mm512_set1_epi32(v); }
  static Acc load(const std::int32_t* p) { return _mm512_loadu_si512(p); }
  static Acc add(Acc a, Acc b) { return _mm512_add_epi32(a, b); }
  static Acc sub(Acc a, Acc b) { return _mm512_sub_epi32(a, b); }
  static Acc max(Acc a, Acc b) { return _mm512_max_epi32(a, b); }
  static Acc min(Acc a, Acc b) { return _mm512_min_epi32(a, b); }
  static Acc bit_and(Acc a, Acc b) { return _mm512_and_si512(a, b); }
  static Acc bit_xor(Acc a, Acc b) { return _mm512_xor_si512(a, b); }
  static Acc shift_left(Acc x, Acc n) { return _mm512_sllv_epi32(x, n); }
  static Acc shift_right(Acc x, Acc n) { return _mm512_srav_epi32(x, n); }
  static Acc sign(Acc x) { return _mm512_srai_epi32(x, 31); }
  static Mask equal(Acc a, Acc b) { return _mm512_cmpeq_epi32_mask(a, b); }
  static Mask greater(Acc a, Acc b) { return _mm512_cmpgt_epi32_mask(a, b); }
  static Acc select(Mask m, Acc a, Acc b) { return _mm512_mask_blend_epi32(m, b, a); }
  static Acc increment(Mask m, Acc x) { return _mm512_mask_add_epi32(x, m, x, set1(1)); }
  // The even and odd lanes' 64-bit products, each + 2^30, bits 31..62 back into their lanes.
  static Acc high_mul(Acc a, Acc b) {
    const __m512i nudge = _mm512_set1_epi64(std::int64_t(1) << 30);
    __m512i even = _mm512_add_epi64(_mm512_mul_epi32(a, b), nudge);
    __m512i odd = _mm512_add_epi64(
        _mm512_mul_epi32(_mm512_srli_epi64(a, 32), _mm512_srli_epi64(b, 32)), nudge);
    even = _mm512_srli_epi64(even, 31);  // bits 31..62 to the low dword
    odd = _mm512_slli_epi64(odd, 1);     // bits 31..62 to the high dword
    return _mm512_mask_blend_epi32(0xAAAA, even, odd);
  }
  static std::int32_t hsum(Acc a) { return _mm512_reduce_add_epi32(a); }

  // conv: VNNI weights [step][16 channels][4 bytes], one zmm per (group, vector).
  using In = __m512i;
  using Weights = __m512i;
  using WT = std::int8_t;
  static constexpr int kWStep = 64;
  static In broadcast(std::int32_t four) { return _mm512_set1_epi32(four); }
  static Weights weights(const WT* p) { return _mm512_loadu_si512(p); }
  static const WT* conv_weights(const ConvPool& a) { return a.w_vnni; }
  static void pack_weights(const std::int8_t* vnni, WT* out) {
    for (int i = 0; i < kWStep; ++i) out[i] = vnni[i];
  }
  // GCC's register allocator turns the intrinsic on arrays of accumulators into a copy per
  // instruction (vmovdqa32 around each vpdpbusd); the asm form pins the accumulator.
  static void dot4(Acc& acc, In x, Weights w) {
    __asm__("vpdpbusd %2, %1, %0" : "+v"(acc) : "v"(x), "v"(w));
  }

  using DenseIn = __m512i;
  static constexpr int kDenseStep = 64;
  static DenseIn dense_in(const std::uint8_t* x) { return _mm512_loadu_si512(x); }
  static void dense_dot(Acc& s, DenseIn x, const std::int8_t* w) {
    s = _mm512_dpbusd_epi32(s, x, _mm512_loadu_si512(w));
  }

  // Clamp + zero point + narrowing of 4 vectors (a, b, c, d: 64 channels in that order) to 64
  // int8, in int16: packs saturates to int16 and adds to int16 with the zero point, which
  // changes a value only where it lies beyond [lo, hi] anyway (lo, hi in int8), so
  // clamp(sat(sat(v) + z), lo + z, hi + z) = clamp(v, lo, hi) + z.
  static __m512i narrow64(Acc a, Acc b, Acc c, Acc d, const Requant& rq) {
    const __m512i z = _mm512_set1_epi16(static_cast<short>(rq.zero_point));
    const __m512i lo = _mm512_set1_epi16(static_cast<short>(rq.lo + rq.zero_point));
    const __m512i hi = _mm512_set1_epi16(static_cast<short>(rq.hi + rq.zero_point));
    __m512i ab = _mm512_adds_epi16(_mm512_packs_epi32(a, b), z);
    __m512i cd = _mm512_adds_epi16(_mm512_packs_epi32(c, d), z);
    ab = _mm512_min_epi16(_mm512_max_epi16(ab, lo), hi);
    cd = _mm512_min_epi16(_mm512_max_epi16(cd, lo), hi);
    // Per 128-bit lane l: dwords a[l], b[l], c[l], d[l] (4 channels each); transpose to a, b,
    // c, d.
    const __m512i idx = _mm512_setr_epi32(0, 4, 8, 12, 1, 5, 9, 13, 2, 6, 10, 14, 3, 7, 11, 15);
    return _mm512_permutexvar_epi32(idx, _mm512_packs_epi16(ab, cd));
  }
  // Vectors by 4 (narrow64), then a pair (the low half of narrow64), then a single one.
  template <int N>
  static void store_requantized(const Acc (&v)[N], const Requant& rq, std::int8_t* q,
                                std::uint8_t* u) {
    constexpr int kQuads = N / 4;
#pragma GCC unroll 8
    for (int i = 0; i < kQuads; ++i) {
      const __m512i b = narrow64(v[4 * i], v[4 * i + 1], v[4 * i + 2], v[4 * i + 3], rq);
      _mm512_storeu_si512(q + 64 * i, b);
      if (u != nullptr)
        _mm512_storeu_si512(u + 64 * i, _mm512_xor_si512(b, _mm512_set1_epi8(-128)));
    }
    constexpr int kAt = 4 * kQuads;
    if constexpr (N - kAt >= 2) {
      const __m256i b =
          _mm512_castsi512_si256(narrow64(v[kAt], v[kAt + 1], v[kAt], v[kAt + 1], rq));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(q + 16 * kAt), b);
      if (u != nullptr) {
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(u + 16 * kAt),
                            _mm256_xor_si256(b, _mm256_set1_epi8(-128)));
      }
    }
    if constexpr ((N - kAt) % 2 == 1) {
      Acc r = max(v[N - 1], set1(rq.lo));
      r = min(r, set1(rq.hi));
      const __m128i b = _mm512_cvtepi32_epi8(add(r, set1(rq.zero_point)));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(q + 16 * (N - 1)), b);
      if (u != nullptr) {
        _mm_storeu_si128(reinterpret_cast<__m128i*>(u + 16 * (N - 1)),
                         _mm_xor_si128(b, _mm_set1_epi8(-128)));
      }
    }
  }

  // round_half_away(clamp(v, -127, 127)) for 16 floats, as int32; a NaN becomes -127 (maxps
  // returns its second operand when either is NaN), like quantize_weight().
  static Acc quantize16(__m512 v) {
    v = _mm512_max_ps(v, _mm512_set1_ps(-127.f));
    v = _mm512_min_ps(v, _mm512_set1_ps(127.f));
    const __m512 sign = _mm512_and_ps(v, _mm512_set1_ps(-0.0f));
    const __m512 a = _mm512_andnot_ps(_mm512_set1_ps(-0.0f), v);
    __m512 t = _mm512_roundscale_ps(a, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC);
    const __mmask16 up = _mm512_cmp_ps_mask(_mm512_sub_ps(a, t), _mm512_set1_ps(0.5f), _CMP_GE_OQ);
    t = _mm512_mask_add_ps(t, up, t, _mm512_set1_ps(1.0f));
    return _mm512_cvtps_epi32(_mm512_or_ps(t, sign));
  }
  static Acc quantize(const float* p, float inv) {
    return quantize16(_mm512_mul_ps(_mm512_loadu_ps(p), _mm512_set1_ps(inv)));
  }
  static Acc quantize_n(const float* p, int n, float inv) {
    const __mmask16 m = first(n);
    return _mm512_maskz_mov_epi32(
        m, quantize16(_mm512_mul_ps(_mm512_maskz_loadu_ps(m, p), _mm512_set1_ps(inv))));
  }
  static void store_bytes(std::int8_t* p, Acc v) {
    _mm_storeu_si128(reinterpret_cast<__m128i*>(p), _mm512_cvtepi32_epi8(v));
  }
  static void store_bytes_n(std::int8_t* p, Acc v, int n) {
    _mm_mask_storeu_epi8(p, first(n), _mm512_cvtepi32_epi8(v));
  }

  // 32 accumulators: conv1 8 conv pixels x 2 vectors = 16, conv2 12 x 2 = 24 (the fastest
  // measured); other convs up to 4 vectors x 4 pixels.
  static constexpr int kConv1NV = 2, kConv1PP = 2;
  static constexpr int kConv2NV = 2, kConv2PP = 3;
  static constexpr int kMaxNV = 4;
  static constexpr int block_pixels(int nv) {
    return nv >= 3 ? 1 : (nv == 2 ? 2 : 4);
  }
};

#include "firmware_like/nn/int8/int8_kernels_impl.inl"

constexpr Int8Kernels kAvx512 = make_int8_kernels("avx512-vnni");

}  // namespace

const Int8Kernels& int8_kernels_avx512() {
  return kAvx512;
}

}  // namespace bcnav::fw::nn::int8k
