// AVX-512 VNNI int8 kernels (compiled with -mavx512f -mavx512bw -mavx512vl -mavx512dq
// -mavx512vnni; called only when avx512_supported()). Everything but the table getter is in
// an anonymous namespace and no std templates or inline library functions are used, so no
// AVX-512 code can leak into other translation units through a shared (COMDAT) symbol.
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

// Pooled pixels per register block of the 32-filter kernels (conv1: 8 conv pixels x 2
// vectors = 16 accumulators; conv2: 12 x 2 = 24), the fastest measured.
constexpr int kPP1 = 2;
constexpr int kPP2 = 3;

inline __m512i load512(const void* p) {
  return _mm512_loadu_si512(p);
}

// acc += dot4(u8 a, s8 b) lane-wise, in place. GCC's register allocator turns the intrinsic on
// arrays of accumulators into a copy per instruction (vmovdqa32 around each vpdpbusd); the
// asm form pins the accumulator to its register.
inline void dpbusd(__m512i& acc, __m512i a, __m512i b) {
  __asm__("vpdpbusd %2, %1, %0" : "+v"(acc) : "v"(a), "v"(b));
}

inline std::int32_t load_u32(const std::uint8_t* p) {
  std::int32_t v;
  __builtin_memcpy(&v, p, 4);
  return v;
}

// gemmlowp SRDHM for b > 0: round(a * b / 2^31) = (a * b + 2^30) >> 31 exactly (the nudge of
// a negative product, 1 - 2^30, followed by a division truncating toward zero gives the same).
inline __m512i srdhm(__m512i a, __m512i b) {
  const __m512i nudge = _mm512_set1_epi64(std::int64_t(1) << 30);
  __m512i even = _mm512_add_epi64(_mm512_mul_epi32(a, b), nudge);
  __m512i odd =
      _mm512_add_epi64(_mm512_mul_epi32(_mm512_srli_epi64(a, 32), _mm512_srli_epi64(b, 32)), nudge);
  even = _mm512_srli_epi64(even, 31);  // bits 31..62 to the low dword
  odd = _mm512_slli_epi64(odd, 1);     // bits 31..62 to the high dword
  return _mm512_mask_blend_epi32(0xAAAA, even, odd);
}

inline __m512i rounding_divide_by_pot(__m512i x, __m512i rs, __m512i mask, __m512i half) {
  const __m512i rem = _mm512_and_si512(x, mask);
  const __m512i thr = _mm512_sub_epi32(half, _mm512_srai_epi32(x, 31));
  const __m512i r = _mm512_srav_epi32(x, rs);
  const __mmask16 up = _mm512_cmpgt_epi32_mask(rem, thr);
  return _mm512_mask_add_epi32(r, up, r, _mm512_set1_epi32(1));
}

inline __m512i saturating_left_shift(__m512i x, __m512i ls) {
  const __m512i s = _mm512_sllv_epi32(x, ls);
  const __mmask16 ok = _mm512_cmpeq_epi32_mask(_mm512_srav_epi32(s, ls), x);
  const __m512i sat = _mm512_xor_si512(_mm512_srai_epi32(x, 31), _mm512_set1_epi32(0x7fffffff));
  return _mm512_mask_blend_epi32(ok, sat, s);
}

// 16 accumulators of channels [c, c + 16) to int8.
inline __m128i requant16(__m512i acc, const Requant& rq, int c) {
  __m512i v = saturating_left_shift(acc, load512(rq.lshift + c));
  v = srdhm(v, load512(rq.mult + c));
  v = rounding_divide_by_pot(v, load512(rq.rshift + c), load512(rq.mask + c), load512(rq.half + c));
  v = _mm512_max_epi32(v, _mm512_set1_epi32(rq.lo));
  v = _mm512_min_epi32(v, _mm512_set1_epi32(rq.hi));
  v = _mm512_add_epi32(v, _mm512_set1_epi32(rq.zero_point));
  return _mm512_cvtepi32_epi8(v);
}

// requant16 up to the clamp: the multiplied accumulators (int32, before clamp and zero point).
// kLshift: some channel has a left shift (else the saturating shift, an identity, is skipped).
template <bool kLshift>
inline __m512i multiply16(__m512i acc, const Requant& rq, int c) {
  __m512i v = acc;
  if (kLshift) v = saturating_left_shift(v, load512(rq.lshift + c));
  v = srdhm(v, load512(rq.mult + c));
  return rounding_divide_by_pot(v, load512(rq.rshift + c), load512(rq.mask + c),
                                load512(rq.half + c));
}

// Clamp + zero point + narrowing of 4 vectors of multiply16 results (a, b, c, d: 64 channels
// in that order) to 64 int8, in int16: packs saturates to int16 and adds to int16 with the zero
// point, which changes a value only where it lies beyond [lo, hi] anyway (lo, hi in int8), so
// clamp(sat(sat(v) + z), lo, hi) = clamp(v, lo - z, hi - z) + z.
inline __m512i narrow64(__m512i a, __m512i b, __m512i c, __m512i d, const Requant& rq) {
  const __m512i z = _mm512_set1_epi16(static_cast<short>(rq.zero_point));
  const __m512i lo = _mm512_set1_epi16(static_cast<short>(rq.lo + rq.zero_point));
  const __m512i hi = _mm512_set1_epi16(static_cast<short>(rq.hi + rq.zero_point));
  __m512i ab = _mm512_adds_epi16(_mm512_packs_epi32(a, b), z);
  __m512i cd = _mm512_adds_epi16(_mm512_packs_epi32(c, d), z);
  ab = _mm512_min_epi16(_mm512_max_epi16(ab, lo), hi);
  cd = _mm512_min_epi16(_mm512_max_epi16(cd, lo), hi);
  // Per 128-bit lane l: dwords a[l], b[l], c[l], d[l] (4 channels each); transpose to a, b, c, d.
  const __m512i idx = _mm512_setr_epi32(0, 4, 8, 12, 1, 5, 9, 13, 2, 6, 10, 14, 3, 7, 11, 15);
  return _mm512_permutexvar_epi32(idx, _mm512_packs_epi16(ab, cd));
}

// The 2x2 maxima of the accumulators of PP pooled pixels (conv pixels 4 pp .. 4 pp + 3),
// requantized and stored (int8 and biased u8).
template <int NV, int PP, bool kLshift = true>
inline void pool_store(const ConvPool& a, const __m512i (&acc)[4 * PP][NV], int py, int px0,
                       int cv0) {
  auto pooled = [&](int pp, int v) {
    return _mm512_max_epi32(_mm512_max_epi32(acc[4 * pp][v], acc[4 * pp + 1][v]),
                            _mm512_max_epi32(acc[4 * pp + 2][v], acc[4 * pp + 3][v]));
  };
  if constexpr (NV == 2) {
    if (a.out_c == 32) {  // all channels: the pooled pixels are contiguous, 64 bytes a pair
      const std::size_t o0 = (std::size_t(py) * a.pooled_w + px0) * 32;
      int pp = 0;
#pragma GCC unroll 4
      for (; pp + 2 <= PP; pp += 2) {
        const __m512i q = narrow64(multiply16<kLshift>(pooled(pp, 0), a.rq, 0),
                                   multiply16<kLshift>(pooled(pp, 1), a.rq, 16),
                                   multiply16<kLshift>(pooled(pp + 1, 0), a.rq, 0),
                                   multiply16<kLshift>(pooled(pp + 1, 1), a.rq, 16), a.rq);
        _mm512_storeu_si512(a.out_q + o0 + std::size_t(pp) * 32, q);
        _mm512_storeu_si512(a.out_u + o0 + std::size_t(pp) * 32,
                            _mm512_xor_si512(q, _mm512_set1_epi8(-128)));
      }
      if (pp < PP) {
        const __m512i v0 = multiply16<kLshift>(pooled(pp, 0), a.rq, 0);
        const __m512i v1 = multiply16<kLshift>(pooled(pp, 1), a.rq, 16);
        const __m256i q = _mm512_castsi512_si256(narrow64(v0, v1, v0, v1, a.rq));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(a.out_q + o0 + std::size_t(pp) * 32), q);
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(a.out_u + o0 + std::size_t(pp) * 32),
                            _mm256_xor_si256(q, _mm256_set1_epi8(-128)));
      }
      return;
    }
  }
#pragma GCC unroll 4
  for (int pp = 0; pp < PP; ++pp) {
    const std::size_t o = (std::size_t(py) * a.pooled_w + px0 + pp) * a.out_c;
#pragma GCC unroll 4
    for (int v = 0; v < NV; ++v) {
      const int c = (cv0 + v) * 16;
      const __m128i q = requant16(pooled(pp, v), a.rq, c);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(a.out_q + o + c), q);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(a.out_u + o + c),
                       _mm_xor_si128(q, _mm_set1_epi8(-128)));
    }
  }
}

// NV channel vectors (16 channels each, starting at vector cv0) of PP pooled pixels
// (4 * PP conv pixels) of pooled row py, starting at pooled column px0. G: the groups per
// kernel row if known at compile time (a.groups), else 0.
template <int NV, int PP, int G>
inline void conv_block(const ConvPool& a, int py, int px0, int cv0) {
  const int groups = G > 0 ? G : a.groups;
  const std::size_t rs = std::size_t(a.in_w) * a.in_c;
  const int nvt = a.out_c / 16;
  constexpr int kPix = 4 * PP;
  const std::uint8_t* ptr[kPix];
#pragma GCC unroll 16
  for (int p = 0; p < kPix; ++p) {
    const int y = 2 * py + ((p & 3) >> 1);
    const int x = 2 * (px0 + p / 4) + (p & 1);
    ptr[p] = a.in + std::size_t(y) * rs + std::size_t(x) * a.in_c;
  }
  __m512i acc[kPix][NV];
#pragma GCC unroll 4
  for (int v = 0; v < NV; ++v) {
    const __m512i b = load512(a.bias + (cv0 + v) * 16);
#pragma GCC unroll 16
    for (int p = 0; p < kPix; ++p) acc[p][v] = b;
  }
#pragma GCC unroll 3
  for (int ky = 0; ky < 3; ++ky) {
    const std::int8_t* wrow = a.w_vnni + (std::size_t(ky) * groups * nvt + cv0) * 64;
    const std::size_t off = ky * rs;
#pragma GCC unroll 4
    for (int g = 0; g < groups; ++g) {
      const std::int8_t* wk = wrow + std::size_t(g) * nvt * 64;
      __m512i w[NV];
#pragma GCC unroll 4
      for (int v = 0; v < NV; ++v) w[v] = load512(wk + v * 64);
#pragma GCC unroll 16
      for (int p = 0; p < kPix; ++p) {
        const __m512i b = _mm512_set1_epi32(load_u32(ptr[p] + off + 4 * g));
#pragma GCC unroll 4
        for (int v = 0; v < NV; ++v) dpbusd(acc[p][v], b, w[v]);
      }
    }
  }
  pool_store<NV, PP>(a, acc, py, px0, cv0);
}

// conv1 of an RGB input with 32 filters (in_c 3, groups 3, out_c 32) in 7 K groups per conv
// pixel instead of 9: each kernel row's 9 bytes (kx, ci) are 2 groups (bytes 0..7) plus byte 8
// (channel 2 of pixel x + 2); the three byte-8s of the kernel rows form the 7th group, read
// from `col` (per input column x: channel 2 of rows y, y + 1, y + 2, then 0). w: the 7 groups'
// weight vectors [group][2] (groups: ky 0 bytes 0-3, 4-7, ky 1 ..., ky 2 ..., the byte-8s).
template <int PP, bool kLshift>
inline void conv1_block(const ConvPool& a, int py, int px0, const std::uint32_t* col0,
                        const std::uint32_t* col1, const std::int8_t* w) {
  const std::size_t rs = std::size_t(a.in_w) * 3;
  constexpr int kPix = 4 * PP;
  __m512i acc[kPix][2];
  {
    const __m512i b0 = load512(a.bias), b1 = load512(a.bias + 16);
#pragma GCC unroll 16
    for (int p = 0; p < kPix; ++p) {
      acc[p][0] = b0;
      acc[p][1] = b1;
    }
  }
  const std::uint8_t* base = a.in + std::size_t(2 * py) * rs + std::size_t(2 * px0) * 3;
#pragma GCC unroll 7
  for (int g = 0; g < 7; ++g) {
    const __m512i w0 = load512(w + g * 128), w1 = load512(w + g * 128 + 64);
#pragma GCC unroll 16
    for (int p = 0; p < kPix; ++p) {
      const int dy = (p & 3) >> 1;
      const int dx = 2 * (p / 4) + (p & 1);
      std::int32_t v;
      if (g < 6) {
        v = load_u32(base + std::size_t(dy + g / 2) * rs + std::size_t(dx) * 3 + 4 * (g & 1));
      } else {
        const std::uint32_t u = (dy == 0 ? col0 : col1)[2 * px0 + dx + 2];
        v = static_cast<std::int32_t>(u);
      }
      const __m512i b = _mm512_set1_epi32(v);
      dpbusd(acc[p][0], b, w0);
      dpbusd(acc[p][1], b, w1);
    }
  }
  pool_store<2, PP, kLshift>(a, acc, py, px0, 0);
}

// Channel 2 of input rows y, y + 1, y + 2 per column, as conv1_block's 7th group.
inline void conv1_columns(const ConvPool& a, int y, std::uint32_t* col) {
  const std::size_t rs = std::size_t(a.in_w) * 3;
  const std::uint8_t* r0 = a.in + std::size_t(y) * rs + 2;
  const std::uint8_t* r1 = r0 + rs;
  const std::uint8_t* r2 = r1 + rs;
  for (int x = 0; x < a.in_w; ++x) {
    const std::size_t i = std::size_t(x) * 3;
    col[x] = std::uint32_t(r0[i]) | std::uint32_t(r1[i]) << 8 | std::uint32_t(r2[i]) << 16;
  }
}

constexpr int kConv1MaxWidth = 1024;

template <bool kLshift>
void conv1_rows(const ConvPool& a, int row_begin, int row_end) {
  alignas(64) std::int8_t w[7 * 128];
  // Groups 0, 1 of each kernel row are the VNNI layout's; group 2's byte 0 (the row's byte 8)
  // goes to byte ky of the 7th group.
  for (int ky = 0; ky < 3; ++ky) {
    for (int g = 0; g < 2; ++g) {
      for (int i = 0; i < 128; ++i) w[(2 * ky + g) * 128 + i] = a.w_vnni[(ky * 3 + g) * 128 + i];
    }
  }
  for (int co = 0; co < 32; ++co) {
    for (int ky = 0; ky < 3; ++ky) w[6 * 128 + co * 4 + ky] = a.w_vnni[(ky * 3 + 2) * 128 + co * 4];
    w[6 * 128 + co * 4 + 3] = 0;
  }
  alignas(64) std::uint32_t col[2][kConv1MaxWidth];
  for (int py = row_begin; py < row_end; ++py) {
    conv1_columns(a, 2 * py, col[0]);
    conv1_columns(a, 2 * py + 1, col[1]);
    int px = 0;
    for (; px + kPP1 <= a.pooled_w; px += kPP1) {
      conv1_block<kPP1, kLshift>(a, py, px, col[0], col[1], w);
    }
    for (; px < a.pooled_w; ++px) conv1_block<1, kLshift>(a, py, px, col[0], col[1], w);
  }
}

template <int NV, int PP, int G = 0>
void conv_row(const ConvPool& a, int py, int cv0) {
  int px = 0;
  for (; px + PP <= a.pooled_w; px += PP) conv_block<NV, PP, G>(a, py, px, cv0);
  for (; px < a.pooled_w; ++px) conv_block<NV, 1, G>(a, py, px, cv0);
}

void conv3x3_pool(const ConvPool& a, int row_begin, int row_end) {
  const int nvt = a.out_c / 16;
  // The paper network's layers (32 filters; conv1 on RGB: 3 groups per kernel row, conv2 on
  // 32 channels: 24), with the group loops unrolled.
  if (nvt == 2 && a.in_c == 3 && a.in_w <= kConv1MaxWidth) {
    bool lshift = false;
    for (int c = 0; c < 32; ++c) lshift = lshift || a.rq.lshift[c] != 0;
    if (lshift) {
      conv1_rows<true>(a, row_begin, row_end);
    } else {
      conv1_rows<false>(a, row_begin, row_end);
    }
    return;
  }
  if (nvt == 2 && a.groups == 3) {
    for (int py = row_begin; py < row_end; ++py) conv_row<2, kPP1, 3>(a, py, 0);
    return;
  }
  if (nvt == 2 && a.groups == 24) {
    for (int py = row_begin; py < row_end; ++py) conv_row<2, kPP2, 24>(a, py, 0);
    return;
  }
  for (int py = row_begin; py < row_end; ++py) {
    for (int cv0 = 0; cv0 < nvt;) {
      const int n = nvt - cv0 < 4 ? nvt - cv0 : 4;
      switch (n) {
        case 4:
          conv_row<4, 1>(a, py, cv0);
          break;
        case 3:
          conv_row<3, 1>(a, py, cv0);
          break;
        case 2:
          conv_row<2, 2>(a, py, cv0);
          break;
        default:
          conv_row<1, 4>(a, py, cv0);
          break;
      }
      cv0 += n;
    }
  }
}

inline std::int32_t finish(__m512i s, std::int32_t bias) {
  const std::int32_t sum = _mm512_reduce_add_epi32(s);
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(sum) +
                                   static_cast<std::uint32_t>(bias));
}

void dense_u8s8(int k_pad, const std::uint8_t* x, const std::int8_t* w, const std::int32_t* bias,
                std::int32_t* acc, int row_begin, int row_end) {
  int o = row_begin;
  for (; o + 4 <= row_end; o += 4) {
    const std::int8_t* r0 = w + std::size_t(o) * k_pad;
    const std::int8_t* r1 = r0 + k_pad;
    const std::int8_t* r2 = r1 + k_pad;
    const std::int8_t* r3 = r2 + k_pad;
    __m512i s0 = _mm512_setzero_si512(), s1 = s0, s2 = s0, s3 = s0;
    for (int i = 0; i < k_pad; i += 64) {
      const __m512i xv = load512(x + i);
      s0 = _mm512_dpbusd_epi32(s0, xv, load512(r0 + i));
      s1 = _mm512_dpbusd_epi32(s1, xv, load512(r1 + i));
      s2 = _mm512_dpbusd_epi32(s2, xv, load512(r2 + i));
      s3 = _mm512_dpbusd_epi32(s3, xv, load512(r3 + i));
    }
    acc[o] = finish(s0, bias[o]);
    acc[o + 1] = finish(s1, bias[o + 1]);
    acc[o + 2] = finish(s2, bias[o + 2]);
    acc[o + 3] = finish(s3, bias[o + 3]);
  }
  for (; o < row_end; ++o) {
    const std::int8_t* r0 = w + std::size_t(o) * k_pad;
    __m512i s0 = _mm512_setzero_si512();
    for (int i = 0; i < k_pad; i += 64) {
      s0 = _mm512_dpbusd_epi32(s0, load512(x + i), load512(r0 + i));
    }
    acc[o] = finish(s0, bias[o]);
  }
}

void requantize(const std::int32_t* acc, int n, int channels, const Requant& rq, std::int8_t* out) {
  for (int i = 0; i < n; i += 16) {
    const __m128i q = requant16(load512(acc + i), rq, i % channels);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + i), q);
  }
}

// round_half_away(clamp(v, -127, 127)) for 16 floats, as int32; a NaN becomes -127 (maxps
// returns its second operand when either is NaN), like quantize_weight().
inline __m512i quantize16(__m512 v) {
  v = _mm512_max_ps(v, _mm512_set1_ps(-127.f));
  v = _mm512_min_ps(v, _mm512_set1_ps(127.f));
  const __m512 sign = _mm512_and_ps(v, _mm512_set1_ps(-0.0f));
  const __m512 a = _mm512_andnot_ps(_mm512_set1_ps(-0.0f), v);
  __m512 t = _mm512_roundscale_ps(a, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC);
  const __mmask16 up = _mm512_cmp_ps_mask(_mm512_sub_ps(a, t), _mm512_set1_ps(0.5f), _CMP_GE_OQ);
  t = _mm512_mask_add_ps(t, up, t, _mm512_set1_ps(1.0f));
  return _mm512_cvtps_epi32(_mm512_or_ps(t, sign));
}

void quantize_rows(int k, int k_pad, const float* w, const float* inv_scale, std::int8_t* q,
                   std::int32_t* row_sum, int row_begin, int row_end) {
  for (int o = row_begin; o < row_end; ++o) {
    const float* src = w + std::size_t(o) * k;
    std::int8_t* dst = q + std::size_t(o) * k_pad;
    const __m512 inv = _mm512_set1_ps(inv_scale[o]);
    __m512i sum = _mm512_setzero_si512();
    int i = 0;
    for (; i + 16 <= k; i += 16) {
      const __m512i v = quantize16(_mm512_mul_ps(_mm512_loadu_ps(src + i), inv));
      sum = _mm512_add_epi32(sum, v);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + i), _mm512_cvtepi32_epi8(v));
    }
    if (i < k) {
      const __mmask16 m = static_cast<__mmask16>((1u << (k - i)) - 1u);
      const __m512i v = _mm512_maskz_mov_epi32(
          m, quantize16(_mm512_mul_ps(_mm512_maskz_loadu_ps(m, src + i), inv)));
      sum = _mm512_add_epi32(sum, v);
      _mm_mask_storeu_epi8(dst + i, m, _mm512_cvtepi32_epi8(v));
      i = k;
    }
    for (; i < k_pad; ++i) dst[i] = 0;
    row_sum[o] = _mm512_reduce_add_epi32(sum);
  }
}

}  // namespace

const Int8Kernels& int8_kernels_avx512() {
  static const Int8Kernels k{"avx512-vnni", conv3x3_pool, dense_u8s8, requantize, quantize_rows};
  return k;
}

}  // namespace bcnav::fw::nn::int8k
