// The AVX2 int8 kernels: int8_kernels_impl.inl over 8-lane ymm operations (compiled with
// -mavx2 -mfma; called only when avx2_supported()). The u8 x s8 products go through vpmaddwd
// on zero-/sign-extended 16-bit values (vpmaddubsw would saturate: 255 * 127 * 2 > 32767).
// Everything but the table getter is in an anonymous namespace and no std templates or inline
// library functions are used, so no AVX2 code can leak into other translation units through a
// shared (COMDAT) symbol.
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
  static constexpr int kLanes = 8;
  using Acc = __m256i;
  using Mask = __m256i;  // all ones where true

  static __m128i load128(const void* p) { return _mm_loadu_si128(static_cast<const __m128i*>(p)); }

  static Acc zero() { return _mm256_setzero_si256(); }
  static Acc set1(std::int32_t v) { return _mm256_set1_epi32(v); }
  static Acc load(const std::int32_t* p) {
    return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p));
  }
  static Acc add(Acc a, Acc b) { return _mm256_add_epi32(a, b); }
  static Acc sub(Acc a, Acc b) { return _mm256_sub_epi32(a, b); }
  static Acc max(Acc a, Acc b) { return _mm256_max_epi32(a, b); }
  static Acc min(Acc a, Acc b) { return _mm256_min_epi32(a, b); }
  static Acc bit_and(Acc a, Acc b) { return _mm256_and_si256(a, b); }
  static Acc bit_xor(Acc a, Acc b) { return _mm256_xor_si256(a, b); }
  static Acc shift_left(Acc x, Acc n) { return _mm256_sllv_epi32(x, n); }
  static Acc shift_right(Acc x, Acc n) { return _mm256_srav_epi32(x, n); }
  static Acc sign(Acc x) { return _mm256_srai_epi32(x, 31); }
  static Mask equal(Acc a, Acc b) { return _mm256_cmpeq_epi32(a, b); }
  static Mask greater(Acc a, Acc b) { return _mm256_cmpgt_epi32(a, b); }
  static Acc select(Mask m, Acc a, Acc b) { return _mm256_blendv_epi8(b, a, m); }
  static Acc increment(Mask m, Acc x) { return _mm256_sub_epi32(x, m); }  // m is -1 or 0
  // The even and odd lanes' 64-bit products, each + 2^30, bits 31..62 back into their lanes.
  static Acc high_mul(Acc a, Acc b) {
    const __m256i nudge = _mm256_set1_epi64x(std::int64_t(1) << 30);
    __m256i even = _mm256_add_epi64(_mm256_mul_epi32(a, b), nudge);
    __m256i odd = _mm256_add_epi64(
        _mm256_mul_epi32(_mm256_srli_epi64(a, 32), _mm256_srli_epi64(b, 32)), nudge);
    even = _mm256_srli_epi64(even, 31);
    odd = _mm256_slli_epi64(odd, 1);
    return _mm256_blend_epi32(even, odd, 0xAA);
  }
  static std::int32_t hsum(Acc s) {
    __m128i v = _mm_add_epi32(_mm256_castsi256_si128(s), _mm256_extracti128_si256(s, 1));
    v = _mm_add_epi32(v, _mm_shuffle_epi32(v, 0x4E));
    v = _mm_add_epi32(v, _mm_shuffle_epi32(v, 0xB1));
    return _mm_cvtsi128_si32(v);
  }

  // conv: weights [step][8 channels][2 pairs][8][2] int16 (ConvPool::w_avx2): pair 0 holds
  // bytes (0, 2) of each channel's group, pair 1 bytes (1, 3); the input group likewise split
  // into 16-bit (u0, u2) and (u1, u3), so two vpmaddwd make the 4-term dot product.
  struct In {
    __m256i u02, u13;
  };
  struct Weights {
    __m256i w02, w13;
  };
  using WT = std::int16_t;
  static constexpr int kWStep = 32;
  static In broadcast(std::int32_t four) {
    const __m256i b = _mm256_set1_epi32(four);
    return {_mm256_and_si256(b, _mm256_set1_epi32(0x00ff00ff)), _mm256_srli_epi16(b, 8)};
  }
  static Weights weights(const WT* p) {
    return {_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)),
            _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p + 16))};
  }
  static const WT* conv_weights(const ConvPool& a) { return a.w_avx2; }
  static void pack_weights(const std::int8_t* vnni, WT* out) {
    for (int c = 0; c < kLanes; ++c) {
      for (int e = 0; e < 4; ++e) out[(e & 1) * 16 + c * 2 + (e >> 1)] = vnni[c * 4 + e];
    }
  }
  static void dot4(Acc& acc, In x, Weights w) {
    acc = _mm256_add_epi32(
        acc, _mm256_add_epi32(_mm256_madd_epi16(x.u02, w.w02), _mm256_madd_epi16(x.u13, w.w13)));
  }

  // dense: 32 bytes a step, widened to 16 bits.
  struct DenseIn {
    __m256i lo, hi;
  };
  static constexpr int kDenseStep = 32;
  static DenseIn dense_in(const std::uint8_t* x) {
    return {_mm256_cvtepu8_epi16(load128(x)), _mm256_cvtepu8_epi16(load128(x + 16))};
  }
  static void dense_dot(Acc& s, DenseIn x, const std::int8_t* w) {
    const __m256i w_lo = _mm256_cvtepi8_epi16(load128(w));
    const __m256i w_hi = _mm256_cvtepi8_epi16(load128(w + 16));
    s = _mm256_add_epi32(
        s, _mm256_add_epi32(_mm256_madd_epi16(x.lo, w_lo), _mm256_madd_epi16(x.hi, w_hi)));
  }

  static Acc clamp_and_offset(Acc v, const Requant& rq) {
    v = _mm256_max_epi32(v, _mm256_set1_epi32(rq.lo));
    v = _mm256_min_epi32(v, _mm256_set1_epi32(rq.hi));
    return _mm256_add_epi32(v, _mm256_set1_epi32(rq.zero_point));
  }
  // Two vectors of 8 int32 (already in [-128, 127]) to 16 int8 in order.
  static __m128i pack16(__m256i lo, __m256i hi) {
    const __m256i w = _mm256_permute4x64_epi64(_mm256_packs_epi32(lo, hi), 0xD8);
    return _mm_packs_epi16(_mm256_castsi256_si128(w), _mm256_extracti128_si256(w, 1));
  }
  // One vector of 8 int32 (in int8 range) to 8 int8 in the low half.
  static __m128i pack8(__m256i v) {
    const __m128i w = _mm_packs_epi32(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1));
    return _mm_packs_epi16(w, w);
  }
  // Vectors by 2 (16 bytes), then a single one (8 bytes).
  template <int N>
  static void store_requantized(const Acc (&v)[N], const Requant& rq, std::int8_t* q,
                                std::uint8_t* u) {
#pragma GCC unroll 8
    for (int i = 0; i < N / 2; ++i) {
      const __m128i b = pack16(clamp_and_offset(v[2 * i], rq), clamp_and_offset(v[2 * i + 1], rq));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(q + 16 * i), b);
      if (u != nullptr) {
        _mm_storeu_si128(reinterpret_cast<__m128i*>(u + 16 * i),
                         _mm_xor_si128(b, _mm_set1_epi8(-128)));
      }
    }
    if constexpr (N % 2 == 1) {
      const __m128i b = pack8(clamp_and_offset(v[N - 1], rq));
      _mm_storel_epi64(reinterpret_cast<__m128i*>(q + 8 * (N - 1)), b);
      if (u != nullptr) {
        _mm_storel_epi64(reinterpret_cast<__m128i*>(u + 8 * (N - 1)),
                         _mm_xor_si128(b, _mm_set1_epi8(-128)));
      }
    }
  }

  // As quantize16() of the AVX-512 file, for 8 floats.
  static Acc quantize8(__m256 v) {
    v = _mm256_max_ps(v, _mm256_set1_ps(-127.f));
    v = _mm256_min_ps(v, _mm256_set1_ps(127.f));
    const __m256 sign = _mm256_and_ps(v, _mm256_set1_ps(-0.0f));
    const __m256 a = _mm256_andnot_ps(_mm256_set1_ps(-0.0f), v);
    __m256 t = _mm256_round_ps(a, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC);
    const __m256 up = _mm256_cmp_ps(_mm256_sub_ps(a, t), _mm256_set1_ps(0.5f), _CMP_GE_OQ);
    t = _mm256_add_ps(t, _mm256_and_ps(up, _mm256_set1_ps(1.0f)));
    return _mm256_cvtps_epi32(_mm256_or_ps(t, sign));
  }
  static Acc quantize(const float* p, float inv) {
    return quantize8(_mm256_mul_ps(_mm256_loadu_ps(p), _mm256_set1_ps(inv)));
  }
  // Through a zero-filled copy; lanes >= n are masked to 0.
  static Acc quantize_n(const float* p, int n, float inv) {
    alignas(32) float tail[8] = {};
    for (int j = 0; j < n; ++j) tail[j] = p[j];
    const __m256i keep =
        _mm256_cmpgt_epi32(_mm256_set1_epi32(n), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
    return _mm256_and_si256(keep,
                            quantize8(_mm256_mul_ps(_mm256_load_ps(tail), _mm256_set1_ps(inv))));
  }
  static void store_bytes(std::int8_t* p, Acc v) {
    _mm_storel_epi64(reinterpret_cast<__m128i*>(p), pack8(v));
  }
  static void store_bytes_n(std::int8_t* p, Acc v, int n) {
    alignas(16) std::int8_t out[16];
    _mm_store_si128(reinterpret_cast<__m128i*>(out), pack8(v));
    for (int j = 0; j < n; ++j) p[j] = out[j];
  }

  // 16 ymm registers: 4 conv pixels x 16 channels (8 accumulators + 4 weight registers).
  static constexpr int kConv1NV = 2, kConv1PP = 1;
  static constexpr int kConv2NV = 2, kConv2PP = 1;
  static constexpr int kMaxNV = 2;
  static constexpr int block_pixels(int nv) {
    return nv == 2 ? 1 : 2;
  }
};

#include "firmware_like/nn/int8/int8_kernels_impl.inl"

constexpr Int8Kernels kAvx2 = make_int8_kernels("avx2");

}  // namespace

const Int8Kernels& int8_kernels_avx2() {
  return kAvx2;
}

}  // namespace bcnav::fw::nn::int8k
