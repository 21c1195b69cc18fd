// The x86 int8 kernels written once over a small per-ISA type V, included by
// int8_kernels_avx2.cpp and int8_kernels_avx512.cpp INSIDE an anonymous namespace of
// bcnav::fw::nn::int8k (so every instantiation has internal linkage and no ISA-specific code
// can be merged across translation units; for the same reason nothing from std is used here).
// Not a header of its own: the including file provides, before the #include,
// nn/int8/int8_kernels.hpp, <cstddef>, <cstdint> and
//
//   struct V {
//     static constexpr int kLanes;   // int32 lanes per register = output channels per vector
//     // kLanes int32 lanes (add, sub and hsum wrap modulo 2^32) and per-lane flags:
//     using Acc, Mask;
//     zero(), set1(i), load(const int32_t*), add, sub, max, min, bit_and, bit_xor,
//     shift_left(x, counts), shift_right(x, counts) (arithmetic; counts in [0, 31]),
//     sign(x) (-1 where x < 0, else 0), equal(a, b), greater(a, b) -> Mask,
//     select(m, a, b) (a where m, else b), increment(m, x) (x + 1 where m),
//     high_mul(a, b)   // (a * b + 2^30) >> 31 on the 64-bit product: gemmlowp SRDHM for b >= 0
//     hsum(x)          // the sum of the lanes
//     // conv: 4 input bytes (one K group, broadcast) against the 4 weights of kLanes channels
//     using In, Weights, WT; kWStep;  // WT: element type of V's packed conv weights, kWStep of
//                                     // them per (K group, channel vector)
//     broadcast(int32 four_bytes) -> In, weights(const WT*) -> Weights,
//     conv_weights(const ConvPool&) -> const WT*  (a.w_vnni or a.w_avx2: [step][vector][kWStep])
//     pack_weights(const int8_t* vnni, WT* out)   // kLanes channels x 4 bytes, VNNI order
//     dot4(Acc& acc, In, Weights)                 // acc += u0 w0 + u1 w1 + u2 w2 + u3 w3
//     // dense: kDenseStep bytes of x against a weight row
//     using DenseIn; kDenseStep; dense_in(const uint8_t*), dense_dot(Acc&, DenseIn, const int8_t*)
//     // N vectors of requantized values before the clamp, channels in order, to int8: writes
//     // clamp(v, rq.lo, rq.hi) + rq.zero_point to q and (u not null) the same + 128 to u
//     template <int N> store_requantized(const Acc (&v)[N], const Requant&, int8_t* q, uint8_t* u)
//     // weight quantization: round_half_away(clamp(p[i] * inv, -127, 127)) per lane (a NaN
//     // product gives -127); _n: lanes >= n are 0 and p[n..] is not read
//     quantize(const float* p, float inv), quantize_n(p, n, inv) -> Acc,
//     store_bytes(int8_t*, Acc), store_bytes_n(int8_t*, Acc, n)  (lanes already in int8)
//     // register blocking: channel vectors (NV) and pooled pixels (PP) per block
//     kConv1NV, kConv1PP    // conv1 on RGB with 32 filters, and any conv of 3 K groups
//     kConv2NV, kConv2PP    // a 32-filter conv of 24 K groups (conv2 of the paper network)
//     kMaxNV, block_pixels(nv)  // any other conv: chunks of up to kMaxNV vectors
//   };
//
// Every output is a sum modulo 2^32 of the same products, then the same lane-wise integer
// requantization, whatever the blocking, tail or row range: all tables give the same bits.

// ---------------------------------------------------------------------------------------------
// Requantization (quantize.hpp's MultiplyByQuantizedMultiplier, lane by lane)
// ---------------------------------------------------------------------------------------------

using Acc = V::Acc;

inline std::int32_t load_u32(const std::uint8_t* p) {
  std::int32_t v;
  __builtin_memcpy(&v, p, 4);
  return v;
}

// x << shift saturated to the int32 range: the shift is undone and compared.
inline Acc saturating_left_shift(Acc x, Acc shift) {
  const Acc shifted = V::shift_left(x, shift);
  const auto exact = V::equal(V::shift_right(shifted, shift), x);
  const Acc saturated = V::bit_xor(V::sign(x), V::set1(0x7fffffff));
  return V::select(exact, shifted, saturated);
}

// gemmlowp RoundingDivideByPOT with the per-channel mask and half (mask >> 1) precomputed.
inline Acc rounding_divide_by_pot(Acc x, Acc shift, Acc mask, Acc half) {
  const Acc remainder = V::bit_and(x, mask);
  const Acc threshold = V::sub(half, V::sign(x));  // half + 1 for x < 0
  return V::increment(V::greater(remainder, threshold), V::shift_right(x, shift));
}

// The requantization of channels [c, c + kLanes) up to the clamp. kLshift: some channel has a
// left shift (else the saturating shift, an identity, is skipped).
template <bool kLshift>
inline Acc multiply(Acc acc, const Requant& rq, int c) {
  Acc v = acc;
  if constexpr (kLshift) v = saturating_left_shift(v, V::load(rq.lshift + c));
  v = V::high_mul(v, V::load(rq.mult + c));
  return rounding_divide_by_pot(v, V::load(rq.rshift + c), V::load(rq.mask + c),
                                V::load(rq.half + c));
}

void requantize(const std::int32_t* acc, int n, int channels, const Requant& rq, std::int8_t* out) {
  constexpr int kVecs = 16 / V::kLanes;  // n and channels are multiples of 16
  for (int i = 0; i < n; i += 16) {
    const int c = i % channels;
    Acc m[kVecs];
    for (int v = 0; v < kVecs; ++v) {
      m[v] = multiply<true>(V::load(acc + i + v * V::kLanes), rq, c + v * V::kLanes);
    }
    V::store_requantized(m, rq, out + i, nullptr);
  }
}

// ---------------------------------------------------------------------------------------------
// 3x3 conv + 2x2 max pool + requantization
// ---------------------------------------------------------------------------------------------

// The 2x2 maxima of the accumulators of PP pooled pixels (conv pixels 4 pp .. 4 pp + 3) of
// channel vectors [cv0, cv0 + NV), requantized and stored (int8 and biased u8).
template <int NV, int PP, bool kLshift>
inline void pool_store(const ConvPool& a, const Acc (&acc)[4 * PP][NV], int py, int px0, int cv0) {
  auto pooled = [&](int pp, int v) {
    return V::max(V::max(acc[4 * pp][v], acc[4 * pp + 1][v]),
                  V::max(acc[4 * pp + 2][v], acc[4 * pp + 3][v]));
  };
  const std::size_t o0 = (std::size_t(py) * a.pooled_w + px0) * a.out_c;
  if (a.out_c == NV * V::kLanes) {  // all channels: the PP pooled pixels are contiguous
    Acc m[PP * NV];
#pragma GCC unroll 16
    for (int pp = 0; pp < PP; ++pp) {
#pragma GCC unroll 4
      for (int v = 0; v < NV; ++v)
        m[pp * NV + v] = multiply<kLshift>(pooled(pp, v), a.rq, v * V::kLanes);
    }
    V::store_requantized(m, a.rq, a.out_q + o0, a.out_u + o0);
    return;
  }
#pragma GCC unroll 16
  for (int pp = 0; pp < PP; ++pp) {
    const std::size_t o = o0 + std::size_t(pp) * a.out_c + std::size_t(cv0) * V::kLanes;
    Acc m[NV];
#pragma GCC unroll 4
    for (int v = 0; v < NV; ++v)
      m[v] = multiply<kLshift>(pooled(pp, v), a.rq, (cv0 + v) * V::kLanes);
    V::store_requantized(m, a.rq, a.out_q + o, a.out_u + o);
  }
}

// NV channel vectors (from vector cv0) of PP pooled pixels (4 * PP conv pixels) of pooled row
// py, from pooled column px0. G: the K groups per kernel row if known at compile time (else 0).
template <int NV, int PP, int G>
inline void conv_block(const ConvPool& a, int py, int px0, int cv0) {
  const int groups = G > 0 ? G : a.groups;
  const std::size_t rs = std::size_t(a.in_w) * a.in_c;
  const int nvt = a.out_c / V::kLanes;
  constexpr int kPix = 4 * PP;
  const std::uint8_t* ptr[kPix];
#pragma GCC unroll 16
  for (int p = 0; p < kPix; ++p) {
    const int y = 2 * py + ((p & 3) >> 1);
    const int x = 2 * (px0 + p / 4) + (p & 1);
    ptr[p] = a.in + std::size_t(y) * rs + std::size_t(x) * a.in_c;
  }
  Acc acc[kPix][NV];
#pragma GCC unroll 4
  for (int v = 0; v < NV; ++v) {
    const Acc b = V::load(a.bias + (cv0 + v) * V::kLanes);
#pragma GCC unroll 16
    for (int p = 0; p < kPix; ++p) acc[p][v] = b;
  }
  const typename V::WT* w_all = V::conv_weights(a);
#pragma GCC unroll 3
  for (int ky = 0; ky < 3; ++ky) {
    const typename V::WT* wrow = w_all + (std::size_t(ky) * groups * nvt + cv0) * V::kWStep;
    const std::size_t off = ky * rs;
#pragma GCC unroll 4
    for (int g = 0; g < groups; ++g) {
      const typename V::WT* wk = wrow + std::size_t(g) * nvt * V::kWStep;
      typename V::Weights w[NV];
#pragma GCC unroll 4
      for (int v = 0; v < NV; ++v) w[v] = V::weights(wk + v * V::kWStep);
#pragma GCC unroll 16
      for (int p = 0; p < kPix; ++p) {
        const typename V::In x = V::broadcast(load_u32(ptr[p] + off + 4 * g));
#pragma GCC unroll 4
        for (int v = 0; v < NV; ++v) V::dot4(acc[p][v], x, w[v]);
      }
    }
  }
  pool_store<NV, PP, true>(a, acc, py, px0, cv0);
}

template <int NV, int PP, int G = 0>
void conv_row(const ConvPool& a, int py, int cv0) {
  int px = 0;
  for (; px + PP <= a.pooled_w; px += PP) conv_block<NV, PP, G>(a, py, px, cv0);
  for (; px < a.pooled_w; ++px) conv_block<NV, 1, G>(a, py, px, cv0);
}

// The channel vectors of pooled row py in chunks of NV (nvt a multiple of NV).
template <int NV, int PP, int G>
void conv_row_chunks(const ConvPool& a, int py) {
  const int nvt = a.out_c / V::kLanes;
  for (int cv0 = 0; cv0 < nvt; cv0 += NV) conv_row<NV, PP, G>(a, py, cv0);
}

// conv1 of an RGB input with 32 filters (in_c 3, 3 K groups per kernel row) in 7 K groups per
// conv pixel instead of 9: each kernel row's 9 bytes (kx, ci) are 2 groups (bytes 0..7) plus
// byte 8 (channel 2 of pixel x + 2); the three byte-8s of the kernel rows form the 7th group,
// read from `col` (per input column x: channel 2 of rows y, y + 1, y + 2, then 0).
constexpr int kConv1Filters = 32;
constexpr int kConv1Vectors = kConv1Filters / V::kLanes;
constexpr int kConv1MaxWidth = 1024;
static_assert(kConv1Vectors % V::kConv1NV == 0, "conv1 blocks must tile its 32 filters");

// NV channel vectors (from cv0) of PP pooled pixels. w: the 7 groups' weights in V's layout,
// [group][vector][kWStep] (groups: ky 0 bytes 0-3, 4-7, ky 1 ..., ky 2 ..., the byte-8s).
template <int NV, int PP, bool kLshift>
inline void conv1_block(const ConvPool& a, int py, int px0, int cv0, const std::uint32_t* col0,
                        const std::uint32_t* col1, const typename V::WT* w) {
  const std::size_t rs = std::size_t(a.in_w) * 3;
  constexpr int kPix = 4 * PP;
  Acc acc[kPix][NV];
#pragma GCC unroll 4
  for (int v = 0; v < NV; ++v) {
    const Acc b = V::load(a.bias + (cv0 + v) * V::kLanes);
#pragma GCC unroll 16
    for (int p = 0; p < kPix; ++p) acc[p][v] = b;
  }
  const std::uint8_t* base = a.in + std::size_t(2 * py) * rs + std::size_t(2 * px0) * 3;
#pragma GCC unroll 7
  for (int g = 0; g < 7; ++g) {
    typename V::Weights wv[NV];
#pragma GCC unroll 4
    for (int v = 0; v < NV; ++v) wv[v] = V::weights(w + (g * kConv1Vectors + cv0 + v) * V::kWStep);
#pragma GCC unroll 16
    for (int p = 0; p < kPix; ++p) {
      const int dy = (p & 3) >> 1;
      const int dx = 2 * (p / 4) + (p & 1);
      std::int32_t four;
      if (g < 6) {
        four = load_u32(base + std::size_t(dy + g / 2) * rs + std::size_t(dx) * 3 + 4 * (g & 1));
      } else {
        four = static_cast<std::int32_t>((dy == 0 ? col0 : col1)[2 * px0 + dx + 2]);
      }
      const typename V::In x = V::broadcast(four);
#pragma GCC unroll 4
      for (int v = 0; v < NV; ++v) V::dot4(acc[p][v], x, wv[v]);
    }
  }
  pool_store<NV, PP, kLshift>(a, acc, py, px0, cv0);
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

template <bool kLshift>
void conv1_rows(const ConvPool& a, int row_begin, int row_end) {
  // The 7 groups' bytes in VNNI order [group][channel][4]: groups 0, 1 of each kernel row are
  // the VNNI layout's; group 2's byte 0 (the row's byte 8) goes to byte ky of the 7th group.
  constexpr int kGroupBytes = kConv1Filters * 4;
  alignas(64) std::int8_t bytes[7 * kGroupBytes];
  for (int ky = 0; ky < 3; ++ky) {
    for (int g = 0; g < 2; ++g) {
      for (int i = 0; i < kGroupBytes; ++i) {
        bytes[(2 * ky + g) * kGroupBytes + i] = a.w_vnni[(ky * 3 + g) * kGroupBytes + i];
      }
    }
  }
  for (int co = 0; co < kConv1Filters; ++co) {
    for (int ky = 0; ky < 3; ++ky) {
      bytes[6 * kGroupBytes + co * 4 + ky] = a.w_vnni[(ky * 3 + 2) * kGroupBytes + co * 4];
    }
    bytes[6 * kGroupBytes + co * 4 + 3] = 0;
  }
  alignas(64) typename V::WT w[7 * kConv1Vectors * V::kWStep];
  for (int g = 0; g < 7; ++g) {
    for (int v = 0; v < kConv1Vectors; ++v) {
      V::pack_weights(bytes + g * kGroupBytes + v * V::kLanes * 4,
                      w + (g * kConv1Vectors + v) * V::kWStep);
    }
  }
  alignas(64) std::uint32_t col[2][kConv1MaxWidth];
  for (int py = row_begin; py < row_end; ++py) {
    conv1_columns(a, 2 * py, col[0]);
    conv1_columns(a, 2 * py + 1, col[1]);
    for (int cv0 = 0; cv0 < kConv1Vectors; cv0 += V::kConv1NV) {
      int px = 0;
      for (; px + V::kConv1PP <= a.pooled_w; px += V::kConv1PP) {
        conv1_block<V::kConv1NV, V::kConv1PP, kLshift>(a, py, px, cv0, col[0], col[1], w);
      }
      for (; px < a.pooled_w; ++px) {
        conv1_block<V::kConv1NV, 1, kLshift>(a, py, px, cv0, col[0], col[1], w);
      }
    }
  }
}

void conv3x3_pool(const ConvPool& a, int row_begin, int row_end) {
  // The paper network's layers (32 filters; conv1 on RGB: 3 groups per kernel row, conv2 on
  // 32 channels: 24), with the group loops unrolled.
  if (a.out_c == kConv1Filters && a.in_c == 3 && a.in_w <= kConv1MaxWidth) {
    bool lshift = false;
    for (int c = 0; c < kConv1Filters; ++c) lshift = lshift || a.rq.lshift[c] != 0;
    if (lshift) {
      conv1_rows<true>(a, row_begin, row_end);
    } else {
      conv1_rows<false>(a, row_begin, row_end);
    }
    return;
  }
  if (a.out_c == kConv1Filters && a.groups == 3) {
    for (int py = row_begin; py < row_end; ++py) {
      conv_row_chunks<V::kConv1NV, V::kConv1PP, 3>(a, py);
    }
    return;
  }
  if (a.out_c == kConv1Filters && a.groups == 24) {
    for (int py = row_begin; py < row_end; ++py) {
      conv_row_chunks<V::kConv2NV, V::kConv2PP, 24>(a, py);
    }
    return;
  }
  const int nvt = a.out_c / V::kLanes;
  for (int py = row_begin; py < row_end; ++py) {
    for (int cv0 = 0; cv0 < nvt;) {
      const int n = nvt - cv0 < V::kMaxNV ? nvt - cv0 : V::kMaxNV;
      if constexpr (V::kMaxNV >= 4) {
        if (n == 4) conv_row<4, V::block_pixels(4)>(a, py, cv0);
      }
      if constexpr (V::kMaxNV >= 3) {
        if (n == 3) conv_row<3, V::block_pixels(3)>(a, py, cv0);
      }
      if (n == 2) conv_row<2, V::block_pixels(2)>(a, py, cv0);
      if (n == 1) conv_row<1, V::block_pixels(1)>(a, py, cv0);
      cv0 += n;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Dense layers: u8 activations against s8 rows
// ---------------------------------------------------------------------------------------------

inline std::int32_t finish(Acc s, std::int32_t bias) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(V::hsum(s)) +
                                   static_cast<std::uint32_t>(bias));
}

void dense_u8s8(int k_pad, const std::uint8_t* x, const std::int8_t* w, const std::int32_t* bias,
                std::int32_t* acc, int row_begin, int row_end) {
  int o = row_begin;
  for (; o + 4 <= row_end; o += 4) {  // 4 rows per pass over x
    const std::int8_t* r0 = w + std::size_t(o) * k_pad;
    const std::int8_t* r1 = r0 + k_pad;
    const std::int8_t* r2 = r1 + k_pad;
    const std::int8_t* r3 = r2 + k_pad;
    Acc s0 = V::zero(), s1 = s0, s2 = s0, s3 = s0;
    for (int i = 0; i < k_pad; i += V::kDenseStep) {
      const typename V::DenseIn xv = V::dense_in(x + i);
      V::dense_dot(s0, xv, r0 + i);
      V::dense_dot(s1, xv, r1 + i);
      V::dense_dot(s2, xv, r2 + i);
      V::dense_dot(s3, xv, r3 + i);
    }
    acc[o] = finish(s0, bias[o]);
    acc[o + 1] = finish(s1, bias[o + 1]);
    acc[o + 2] = finish(s2, bias[o + 2]);
    acc[o + 3] = finish(s3, bias[o + 3]);
  }
  for (; o < row_end; ++o) {
    const std::int8_t* r0 = w + std::size_t(o) * k_pad;
    Acc s0 = V::zero();
    for (int i = 0; i < k_pad; i += V::kDenseStep) V::dense_dot(s0, V::dense_in(x + i), r0 + i);
    acc[o] = finish(s0, bias[o]);
  }
}

// ---------------------------------------------------------------------------------------------
// Weight quantization of dense rows
// ---------------------------------------------------------------------------------------------

void quantize_rows(int k, int k_pad, const float* w, const float* inv_scale, std::int8_t* q,
                   std::int32_t* row_sum, int row_begin, int row_end) {
  for (int o = row_begin; o < row_end; ++o) {
    const float* src = w + std::size_t(o) * k;
    std::int8_t* dst = q + std::size_t(o) * k_pad;
    const float inv = inv_scale[o];
    Acc sum = V::zero();
    int i = 0;
    for (; i + V::kLanes <= k; i += V::kLanes) {
      const Acc v = V::quantize(src + i, inv);
      sum = V::add(sum, v);
      V::store_bytes(dst + i, v);
    }
    if (i < k) {  // the last 1 .. kLanes - 1 columns
      const int n = k - i;
      const Acc v = V::quantize_n(src + i, n, inv);
      sum = V::add(sum, v);
      V::store_bytes_n(dst + i, v, n);
      i = k;
    }
    for (; i < k_pad; ++i) dst[i] = 0;
    row_sum[o] = V::hsum(sum);
  }
}

constexpr Int8Kernels make_int8_kernels(const char* name) {
  return Int8Kernels{name, conv3x3_pool, dense_u8s8, requantize, quantize_rows};
}
