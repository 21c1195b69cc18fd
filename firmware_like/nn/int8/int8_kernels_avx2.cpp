// AVX2 int8 kernels (compiled with -mavx2 -mfma; called only when avx2_supported()). The
// u8 x s8 products go through vpmaddwd on zero-/sign-extended 16-bit values (vpmaddubsw would
// saturate: 255 * 127 * 2 > 32767). Everything but the table getter is in an anonymous
// namespace and no std templates or inline library functions are used, so no AVX2 code can
// leak into other translation units through a shared (COMDAT) symbol.
// GCC 12 reports its own _mm*_undefined_*() placeholders (`__m512i __Y = __Y;`) inside the
// intrinsics as uninitialized once they are inlined at -O3: a false positive of the headers.
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>

#include <cstddef>
#include <cstdint>

#include "nn/int8/int8_kernels.hpp"

namespace bcnav::fw::nn::int8k {
namespace {

inline __m256i load256(const void* p) {
  return _mm256_loadu_si256(static_cast<const __m256i*>(p));
}
inline __m128i load128(const void* p) {
  return _mm_loadu_si128(static_cast<const __m128i*>(p));
}

inline std::int32_t load_u32(const std::uint8_t* p) {
  std::int32_t v;
  __builtin_memcpy(&v, p, 4);
  return v;
}

// See the AVX-512 file: SRDHM for b > 0 is (a * b + 2^30) >> 31 exactly.
inline __m256i srdhm(__m256i a, __m256i b) {
  const __m256i nudge = _mm256_set1_epi64x(std::int64_t(1) << 30);
  __m256i even = _mm256_add_epi64(_mm256_mul_epi32(a, b), nudge);
  __m256i odd =
      _mm256_add_epi64(_mm256_mul_epi32(_mm256_srli_epi64(a, 32), _mm256_srli_epi64(b, 32)), nudge);
  even = _mm256_srli_epi64(even, 31);
  odd = _mm256_slli_epi64(odd, 1);
  return _mm256_blend_epi32(even, odd, 0xAA);
}

inline __m256i rounding_divide_by_pot(__m256i x, __m256i rs, __m256i mask, __m256i half) {
  const __m256i rem = _mm256_and_si256(x, mask);
  const __m256i thr = _mm256_sub_epi32(half, _mm256_srai_epi32(x, 31));
  const __m256i r = _mm256_srav_epi32(x, rs);
  return _mm256_sub_epi32(r, _mm256_cmpgt_epi32(rem, thr));
}

inline __m256i saturating_left_shift(__m256i x, __m256i ls) {
  const __m256i s = _mm256_sllv_epi32(x, ls);
  const __m256i ok = _mm256_cmpeq_epi32(_mm256_srav_epi32(s, ls), x);
  const __m256i sat = _mm256_xor_si256(_mm256_srai_epi32(x, 31), _mm256_set1_epi32(0x7fffffff));
  return _mm256_blendv_epi8(sat, s, ok);
}

inline __m256i requant8(__m256i acc, const Requant& rq, int c) {
  __m256i v = saturating_left_shift(acc, load256(rq.lshift + c));
  v = srdhm(v, load256(rq.mult + c));
  v = rounding_divide_by_pot(v, load256(rq.rshift + c), load256(rq.mask + c), load256(rq.half + c));
  v = _mm256_max_epi32(v, _mm256_set1_epi32(rq.lo));
  v = _mm256_min_epi32(v, _mm256_set1_epi32(rq.hi));
  return _mm256_add_epi32(v, _mm256_set1_epi32(rq.zero_point));
}

// Two vectors of 8 int32 (already in [-128, 127]) to 16 int8 in order.
inline __m128i pack16(__m256i lo, __m256i hi) {
  const __m256i w = _mm256_permute4x64_epi64(_mm256_packs_epi32(lo, hi), 0xD8);
  return _mm_packs_epi16(_mm256_castsi256_si128(w), _mm256_extracti128_si256(w, 1));
}

// Channels [c, c + 16) of the 4 conv pixels of pooled pixel (py, px).
inline void conv_block(const ConvPool& a, int py, int px, int c) {
  const std::size_t rs = std::size_t(a.in_w) * a.in_c;
  const int n8 = a.out_c / 8;
  const std::uint8_t* ptr[4];
  for (int p = 0; p < 4; ++p) {
    const int y = 2 * py + (p >> 1);
    const int x = 2 * px + (p & 1);
    ptr[p] = a.in + std::size_t(y) * rs + std::size_t(x) * a.in_c;
  }
  __m256i acc[4][2];
  const __m256i b0 = load256(a.bias + c), b1 = load256(a.bias + c + 8);
  for (int p = 0; p < 4; ++p) {
    acc[p][0] = b0;
    acc[p][1] = b1;
  }
  const __m256i lo_bytes = _mm256_set1_epi32(0x00ff00ff);
  const int j0 = c / 8;
  for (int ky = 0; ky < 3; ++ky) {
    const std::size_t off = ky * rs;
    for (int g = 0; g < a.groups; ++g) {
      const std::int16_t* wk = a.w_avx2 + ((std::size_t(ky) * a.groups + g) * n8 + j0) * 32;
      const __m256i w00 = load256(wk), w01 = load256(wk + 16);       // channels c..c+7
      const __m256i w10 = load256(wk + 32), w11 = load256(wk + 48);  // c+8..c+15
#pragma GCC unroll 4
      for (int p = 0; p < 4; ++p) {
        const __m256i b = _mm256_set1_epi32(load_u32(ptr[p] + off + 4 * g));
        const __m256i b02 = _mm256_and_si256(b, lo_bytes);  // int16 (u0, u2)
        const __m256i b13 = _mm256_srli_epi16(b, 8);        // int16 (u1, u3)
        acc[p][0] = _mm256_add_epi32(
            acc[p][0], _mm256_add_epi32(_mm256_madd_epi16(b02, w00), _mm256_madd_epi16(b13, w01)));
        acc[p][1] = _mm256_add_epi32(
            acc[p][1], _mm256_add_epi32(_mm256_madd_epi16(b02, w10), _mm256_madd_epi16(b13, w11)));
      }
    }
  }
  const std::size_t o = (std::size_t(py) * a.pooled_w + px) * a.out_c + c;
  __m256i m[2];
  for (int h = 0; h < 2; ++h) {
    m[h] = _mm256_max_epi32(_mm256_max_epi32(acc[0][h], acc[1][h]),
                            _mm256_max_epi32(acc[2][h], acc[3][h]));
    m[h] = requant8(m[h], a.rq, c + 8 * h);
  }
  const __m128i q = pack16(m[0], m[1]);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(a.out_q + o), q);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(a.out_u + o), _mm_xor_si128(q, _mm_set1_epi8(-128)));
}

void conv3x3_pool(const ConvPool& a, int row_begin, int row_end) {
  for (int py = row_begin; py < row_end; ++py) {
    for (int c = 0; c < a.out_c; c += 16) {
      for (int px = 0; px < a.pooled_w; ++px) conv_block(a, py, px, c);
    }
  }
}

inline std::int32_t hsum(__m256i s) {
  __m128i v = _mm_add_epi32(_mm256_castsi256_si128(s), _mm256_extracti128_si256(s, 1));
  v = _mm_add_epi32(v, _mm_shuffle_epi32(v, 0x4E));
  v = _mm_add_epi32(v, _mm_shuffle_epi32(v, 0xB1));
  return _mm_cvtsi128_si32(v);
}

inline std::int32_t finish(__m256i s, std::int32_t bias) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(hsum(s)) +
                                   static_cast<std::uint32_t>(bias));
}

inline __m256i dot32(__m256i x_lo, __m256i x_hi, const std::int8_t* w) {
  const __m256i w_lo = _mm256_cvtepi8_epi16(load128(w));
  const __m256i w_hi = _mm256_cvtepi8_epi16(load128(w + 16));
  return _mm256_add_epi32(_mm256_madd_epi16(x_lo, w_lo), _mm256_madd_epi16(x_hi, w_hi));
}

void dense_u8s8(int k_pad, const std::uint8_t* x, const std::int8_t* w, const std::int32_t* bias,
                std::int32_t* acc, int row_begin, int row_end) {
  int o = row_begin;
  for (; o + 4 <= row_end; o += 4) {
    const std::int8_t* r0 = w + std::size_t(o) * k_pad;
    const std::int8_t* r1 = r0 + k_pad;
    const std::int8_t* r2 = r1 + k_pad;
    const std::int8_t* r3 = r2 + k_pad;
    __m256i s0 = _mm256_setzero_si256(), s1 = s0, s2 = s0, s3 = s0;
    for (int i = 0; i < k_pad; i += 32) {
      const __m256i x_lo = _mm256_cvtepu8_epi16(load128(x + i));
      const __m256i x_hi = _mm256_cvtepu8_epi16(load128(x + i + 16));
      s0 = _mm256_add_epi32(s0, dot32(x_lo, x_hi, r0 + i));
      s1 = _mm256_add_epi32(s1, dot32(x_lo, x_hi, r1 + i));
      s2 = _mm256_add_epi32(s2, dot32(x_lo, x_hi, r2 + i));
      s3 = _mm256_add_epi32(s3, dot32(x_lo, x_hi, r3 + i));
    }
    acc[o] = finish(s0, bias[o]);
    acc[o + 1] = finish(s1, bias[o + 1]);
    acc[o + 2] = finish(s2, bias[o + 2]);
    acc[o + 3] = finish(s3, bias[o + 3]);
  }
  for (; o < row_end; ++o) {
    const std::int8_t* r0 = w + std::size_t(o) * k_pad;
    __m256i s0 = _mm256_setzero_si256();
    for (int i = 0; i < k_pad; i += 32) {
      const __m256i x_lo = _mm256_cvtepu8_epi16(load128(x + i));
      const __m256i x_hi = _mm256_cvtepu8_epi16(load128(x + i + 16));
      s0 = _mm256_add_epi32(s0, dot32(x_lo, x_hi, r0 + i));
    }
    acc[o] = finish(s0, bias[o]);
  }
}

void requantize(const std::int32_t* acc, int n, int channels, const Requant& rq, std::int8_t* out) {
  for (int i = 0; i < n; i += 16) {
    const int c = i % channels;
    const __m128i q =
        pack16(requant8(load256(acc + i), rq, c), requant8(load256(acc + i + 8), rq, c + 8));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + i), q);
  }
}

// As quantize16() of the AVX-512 file, for 8 floats.
inline __m256i quantize8(__m256 v) {
  v = _mm256_max_ps(v, _mm256_set1_ps(-127.f));
  v = _mm256_min_ps(v, _mm256_set1_ps(127.f));
  const __m256 sign = _mm256_and_ps(v, _mm256_set1_ps(-0.0f));
  const __m256 a = _mm256_andnot_ps(_mm256_set1_ps(-0.0f), v);
  __m256 t = _mm256_round_ps(a, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC);
  const __m256 up = _mm256_cmp_ps(_mm256_sub_ps(a, t), _mm256_set1_ps(0.5f), _CMP_GE_OQ);
  t = _mm256_add_ps(t, _mm256_and_ps(up, _mm256_set1_ps(1.0f)));
  return _mm256_cvtps_epi32(_mm256_or_ps(t, sign));
}

inline void store8(std::int8_t* dst, __m256i v) {
  const __m128i w = _mm_packs_epi32(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1));
  _mm_storel_epi64(reinterpret_cast<__m128i*>(dst), _mm_packs_epi16(w, w));
}

void quantize_rows(int k, int k_pad, const float* w, const float* inv_scale, std::int8_t* q,
                   std::int32_t* row_sum, int row_begin, int row_end) {
  for (int o = row_begin; o < row_end; ++o) {
    const float* src = w + std::size_t(o) * k;
    std::int8_t* dst = q + std::size_t(o) * k_pad;
    const __m256 inv = _mm256_set1_ps(inv_scale[o]);
    __m256i sum = _mm256_setzero_si256();
    int i = 0;
    for (; i + 8 <= k; i += 8) {
      const __m256i v = quantize8(_mm256_mul_ps(_mm256_loadu_ps(src + i), inv));
      sum = _mm256_add_epi32(sum, v);
      store8(dst + i, v);
    }
    if (i < k) {  // the last 1..7 columns through a zero-filled copy
      alignas(32) float tail[8] = {};
      alignas(32) std::int8_t out[8] = {};
      const int n = k - i;
      for (int j = 0; j < n; ++j) tail[j] = src[i + j];
      const __m256i keep =
          _mm256_cmpgt_epi32(_mm256_set1_epi32(n), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
      const __m256i v = _mm256_and_si256(keep, quantize8(_mm256_mul_ps(_mm256_load_ps(tail), inv)));
      sum = _mm256_add_epi32(sum, v);
      store8(out, v);
      for (int j = 0; j < n; ++j) dst[i + j] = out[j];
      i = k;
    }
    for (; i < k_pad; ++i) dst[i] = 0;
    row_sum[o] = hsum(sum);
  }
}

}  // namespace

const Int8Kernels& int8_kernels_avx2() {
  static const Int8Kernels k{"avx2", conv3x3_pool, dense_u8s8, requantize, quantize_rows};
  return k;
}

}  // namespace bcnav::fw::nn::int8k
