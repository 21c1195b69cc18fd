// The fast float kernels written once over a small vector type V, included by portable.cpp,
// avx2.cpp and avx512.cpp INSIDE an anonymous namespace (so every instantiation has internal
// linkage and no ISA-specific code can be merged across translation units). Not a header of
// its own: the including file provides, before the #include,
//
//   struct V {                       // one SIMD register of W floats
//     using T = ...; static constexpr int W = ...;
//     zero(), set1(f), load(p), store(p, t), load_n(p, n), store_n(p, t, n)  (n < W, masked:
//     no access beyond p[n-1]), fma(a, b, c) = a*b+c, mul, add, sub, max, abs,
//     hsum(t), hmax(t) (fixed reduction order), prefetch(p),
//     pool_backward(a, b, c, d, g, da, db, dc, dd)  (g to the first maximum of a..d if > 0)
//   };
//   constexpr int kConvNV, kConvAcc;   // conv forward: vectors per channel block, accumulators
//   constexpr int kDenseRows;          // dense forward: rows per pass over x
//   constexpr int kBwNV, kBwK;         // conv weight gradient: vectors of co, ci per sweep
//   constexpr int kBdNV, kBdPC;        // conv input gradient: vectors of ci, pixels per tile
//
// and the std headers <algorithm>, <cassert>, <cstddef>. Every output element is computed by
// the same sequence of lane-wise operations whichever tile, tail or range it falls in, so the
// results are bit-identical however the caller splits the work.

#if defined(__GNUC__)
#define BCNAV_NN_INLINE inline __attribute__((always_inline))
#else
#define BCNAV_NN_INLINE inline
#endif

using VT = V::T;
using std::ptrdiff_t;
constexpr int W = V::W;

// -------------------------------------------------------------------------------------------
// conv3x3 forward (+ ReLU, + 2x2 max pool)
// -------------------------------------------------------------------------------------------

// Columns per tile for NV vectors of channels and 2 rows.
constexpr int conv_pc(int nv) {
  const int p = (kConvAcc / (2 * nv)) & ~1;
  return p < 2 ? 2 : p;
}

// acc[r][c][v] = b + conv at pixel (y0 + r, x0 + c), channels cb + v*W ...; `in` points at
// in[y0][x0][0], `w` at w[0][0][0][cb], `bias` at b[cb].
template <int NV, int PR, int PC>
BCNAV_NN_INLINE void conv_tile(const float* in, int in_w, int in_c, const float* w, int out_c,
                               const float* bias, VT (&out)[PR][PC][NV]) {
  // A local accumulator array whose address does not escape: with the portable V (a struct of
  // floats) the compiler could otherwise not keep it in registers across the float loads.
  VT acc[PR][PC][NV];
  VT bv[NV];
  for (int v = 0; v < NV; ++v) bv[v] = V::load(bias + v * W);
  for (int r = 0; r < PR; ++r)
    for (int c = 0; c < PC; ++c)
      for (int v = 0; v < NV; ++v) acc[r][c][v] = bv[v];
  const ptrdiff_t row = ptrdiff_t(in_w) * in_c;
  for (int ky = 0; ky < 3; ++ky)
    for (int kx = 0; kx < 3; ++kx) {
      const float* ip = in + ky * row + kx * in_c;
      const float* wp = w + ptrdiff_t(ky * 3 + kx) * in_c * out_c;
      for (int ci = 0; ci < in_c; ++ci) {
        VT wv[NV];
        for (int v = 0; v < NV; ++v) wv[v] = V::load(wp + ptrdiff_t(ci) * out_c + v * W);
        for (int r = 0; r < PR; ++r)
          for (int c = 0; c < PC; ++c) {
            const VT xv = V::set1(ip[r * row + ptrdiff_t(c) * in_c + ci]);
            for (int v = 0; v < NV; ++v) acc[r][c][v] = V::fma(xv, wv[v], acc[r][c][v]);
          }
      }
    }
  for (int r = 0; r < PR; ++r)
    for (int c = 0; c < PC; ++c)
      for (int v = 0; v < NV; ++v) out[r][c][v] = acc[r][c][v];
}

// One tile of n <= PC columns at (y0, x0) for channel block cb: writes ReLU(conv) to `cout`
// (conv_out at [y0][x0][cb], row stride out_w pixels; skipped if null) and, for PR == 2, the
// 2x2 max of ReLU(conv) for the n/2 column pairs to `pout` (pooled at [y0/2][x0/2][cb]).
template <int NV, int PR, int PC>
void conv_cols(int n, const float* in, int in_w, int in_c, const float* w, int out_c,
               const float* bias, float* cout, int out_w, float* pout) {
  if constexpr (PC > 1) {
    if (n < PC) {
      conv_cols<NV, PR, PC - 1>(n, in, in_w, in_c, w, out_c, bias, cout, out_w, pout);
      return;
    }
  }
  VT acc[PR][PC][NV];
  conv_tile<NV, PR, PC>(in, in_w, in_c, w, out_c, bias, acc);
  const VT z = V::zero();
  if (cout != nullptr)
    for (int r = 0; r < PR; ++r)
      for (int c = 0; c < PC; ++c)
        for (int v = 0; v < NV; ++v)
          V::store(cout + (ptrdiff_t(r) * out_w + c) * out_c + v * W, V::max(acc[r][c][v], z));
  if constexpr (PR == 2) {
    if (pout != nullptr)
      for (int j = 0; j < PC / 2; ++j)
        for (int v = 0; v < NV; ++v) {
          const VT m = V::max(V::max(acc[0][2 * j][v], acc[0][2 * j + 1][v]),
                              V::max(acc[1][2 * j][v], acc[1][2 * j + 1][v]));
          V::store(pout + ptrdiff_t(j) * out_c + v * W, V::max(m, z));
        }
  }
}

// PR conv rows from y0, columns [0, ncols), all channel blocks.
template <int PR>
void conv_rows(const ConvGeom& g, const float* in, const float* w, const float* b, int y0,
               int ncols, float* cout_row, float* pout_row) {
  const int out_w = g.out_w();
  for (int cb = 0; cb < g.out_c; cb += kConvNV * W) {
    const int nv = std::min(kConvNV, (g.out_c - cb) / W);
    const auto run = [&](auto nv_tag) {
      constexpr int NV = decltype(nv_tag)::value;
      constexpr int PC = conv_pc(NV);
      for (int x0 = 0; x0 < ncols; x0 += PC) {
        const int n = std::min(PC, ncols - x0);
        conv_cols<NV, PR, PC>(n, in + (ptrdiff_t(y0) * g.in_w + x0) * g.in_c, g.in_w, g.in_c,
                              w + cb, g.out_c, b + cb,
                              cout_row ? cout_row + ptrdiff_t(x0) * g.out_c + cb : nullptr, out_w,
                              pout_row ? pout_row + ptrdiff_t(x0 / 2) * g.out_c + cb : nullptr);
      }
    };
    if constexpr (kConvNV >= 4) {
      if (nv == 4) {
        run(std::integral_constant<int, 4>{});
        continue;
      }
    }
    if constexpr (kConvNV >= 3) {
      if (nv == 3) {
        run(std::integral_constant<int, 3>{});
        continue;
      }
    }
    if constexpr (kConvNV >= 2) {
      if (nv == 2) {
        run(std::integral_constant<int, 2>{});
        continue;
      }
    }
    run(std::integral_constant<int, 1>{});
  }
}

void conv3x3_relu(const ConvGeom& g, const float* in, const float* w, const float* b, float* out,
                  Range rows) {
  assert(g.out_c % 16 == 0 && g.in_c >= 1);
  const int ow = g.out_w();
  int y = rows.begin;
  for (; y + 2 <= rows.end; y += 2)
    conv_rows<2>(g, in, w, b, y, ow, out + ptrdiff_t(y) * ow * g.out_c, nullptr);
  if (y < rows.end) conv_rows<1>(g, in, w, b, y, ow, out + ptrdiff_t(y) * ow * g.out_c, nullptr);
}

void conv3x3_relu_pool(const ConvGeom& g, const float* in, const float* w, const float* b,
                       float* conv_out, float* pooled, Range pooled_rows) {
  assert(g.out_c % 16 == 0 && g.in_c >= 1);
  const int ow = g.out_w(), pw = g.pooled_w();
  // Without conv_out an odd last column is never needed.
  const int ncols = conv_out != nullptr ? ow : 2 * pw;
  for (int py = pooled_rows.begin; py < pooled_rows.end; ++py)
    conv_rows<2>(g, in, w, b, 2 * py, ncols,
                 conv_out ? conv_out + ptrdiff_t(2 * py) * ow * g.out_c : nullptr,
                 pooled + ptrdiff_t(py) * pw * g.out_c);
  if (conv_out != nullptr && pooled_rows.end == g.pooled_h() && g.out_h() % 2 == 1) {
    const int y = g.out_h() - 1;
    conv_rows<1>(g, in, w, b, y, ow, conv_out + ptrdiff_t(y) * ow * g.out_c, nullptr);
  }
}

// -------------------------------------------------------------------------------------------
// max pooling and its backward (plain loops over channels; the compiler vectorises them)
// -------------------------------------------------------------------------------------------

void maxpool2x2(int h, int w, int c, const float* in, float* out, Range pooled_rows) {
  (void)h;
  const int pw = w / 2;
  for (int py = pooled_rows.begin; py < pooled_rows.end; ++py) {
    const float* r0 = in + ptrdiff_t(2 * py) * w * c;
    const float* r1 = r0 + ptrdiff_t(w) * c;
    float* o = out + ptrdiff_t(py) * pw * c;
    for (int px = 0; px < pw; ++px) {
      const float* a = r0 + ptrdiff_t(2 * px) * c;
      const float* bq = r1 + ptrdiff_t(2 * px) * c;
      float* op = o + ptrdiff_t(px) * c;
      for (int ch = 0; ch < c; ++ch) {
        const float m0 = a[ch] > a[ch + c] ? a[ch] : a[ch + c];
        const float m1 = bq[ch] > bq[ch + c] ? bq[ch] : bq[ch + c];
        op[ch] = m0 > m1 ? m0 : m1;
      }
    }
  }
}

void maxpool2x2_relu_backward(int h, int w, int c, const float* conv_out, const float* d_pooled,
                              float* d_conv, Range pooled_rows) {
  const int ph = h / 2, pw = w / 2;
  const ptrdiff_t rs = ptrdiff_t(w) * c;
  for (int py = pooled_rows.begin; py < pooled_rows.end; ++py) {
    const float* a0 = conv_out + ptrdiff_t(2 * py) * rs;
    const float* a1 = a0 + rs;
    float* d0 = d_conv + ptrdiff_t(2 * py) * rs;
    float* d1 = d0 + rs;
    const float* dp = d_pooled + ptrdiff_t(py) * pw * c;
    for (int px = 0; px < pw; ++px) {
      const ptrdiff_t o = ptrdiff_t(2 * px) * c;
      const float* gp = dp + ptrdiff_t(px) * c;
      for (int ch = 0; ch < c; ch += W) {
        const int n = std::min(W, c - ch);
        VT g00, g01, g10, g11;
        if (n == W) {
          V::pool_backward(V::load(a0 + o + ch), V::load(a0 + o + c + ch), V::load(a1 + o + ch),
                           V::load(a1 + o + c + ch), V::load(gp + ch), g00, g01, g10, g11);
          V::store(d0 + o + ch, g00);
          V::store(d0 + o + c + ch, g01);
          V::store(d1 + o + ch, g10);
          V::store(d1 + o + c + ch, g11);
        } else {
          V::pool_backward(V::load_n(a0 + o + ch, n), V::load_n(a0 + o + c + ch, n),
                           V::load_n(a1 + o + ch, n), V::load_n(a1 + o + c + ch, n),
                           V::load_n(gp + ch, n), g00, g01, g10, g11);
          V::store_n(d0 + o + ch, g00, n);
          V::store_n(d0 + o + c + ch, g01, n);
          V::store_n(d1 + o + ch, g10, n);
          V::store_n(d1 + o + c + ch, g11, n);
        }
      }
    }
    if (w % 2 == 1)
      for (int ch = 0; ch < c; ++ch) {
        d0[ptrdiff_t(w - 1) * c + ch] = 0.0f;
        d1[ptrdiff_t(w - 1) * c + ch] = 0.0f;
      }
  }
  if (pooled_rows.end == ph && h % 2 == 1) {
    float* d = d_conv + ptrdiff_t(h - 1) * rs;
    for (ptrdiff_t i = 0; i < rs; ++i) d[i] = 0.0f;
  }
}

// -------------------------------------------------------------------------------------------
// dense forward
// -------------------------------------------------------------------------------------------

constexpr int kDensePrefetch = 512;  // floats ahead in each weight row

template <int R>
BCNAV_NN_INLINE void dense_rows(int in, const float* x, const float* w, const float* b, float* y,
                                int o) {
  VT acc[R];
  const float* wr[R];
  for (int r = 0; r < R; ++r) {
    acc[r] = V::zero();
    wr[r] = w + ptrdiff_t(o + r) * in;
  }
  int i = 0;
  for (; i + W <= in; i += W) {
    if (i + kDensePrefetch < in)
      for (int r = 0; r < R; ++r) V::prefetch(wr[r] + i + kDensePrefetch);
    const VT xv = V::load(x + i);
    for (int r = 0; r < R; ++r) acc[r] = V::fma(V::load(wr[r] + i), xv, acc[r]);
  }
  if (i < in) {
    const int n = in - i;
    const VT xv = V::load_n(x + i, n);
    for (int r = 0; r < R; ++r) acc[r] = V::fma(V::load_n(wr[r] + i, n), xv, acc[r]);
  }
  for (int r = 0; r < R; ++r) y[o + r] = b[o + r] + V::hsum(acc[r]);
}

void dense(int in, const float* x, const float* w, const float* b, float* y, Range outs) {
  int o = outs.begin;
  for (; o + kDenseRows <= outs.end; o += kDenseRows) dense_rows<kDenseRows>(in, x, w, b, y, o);
  for (; o < outs.end; ++o) dense_rows<1>(in, x, w, b, y, o);
}

// -------------------------------------------------------------------------------------------
// dense backward fused with the Nesterov step: columns in chunks (dx of a chunk stays in L1),
// rows of the chunk R at a time (R streams of w and v each, sequential). dx[i] accumulates the
// rows in ascending order, one fma each, whatever the grouping.
// -------------------------------------------------------------------------------------------

constexpr int kDbChunk = 8192;  // columns
constexpr int kDbRows = 4;

template <int R, bool Full>
BCNAV_NN_INLINE void dbw_step(int i, int n, const float* x, float* dx, bool dx_first,
                              float* const (&wr)[R], float* const (&vr)[R], const VT (&dyv)[R],
                              VT (&am)[R], VT vlr, VT vmu) {
  const auto ld = [n](const float* p) { return Full ? V::load(p) : V::load_n(p, n); };
  const auto st = [n](float* p, VT t) {
    if (Full)
      V::store(p, t);
    else
      V::store_n(p, t, n);
  };
  const VT xv = ld(x + i);
  VT dxv = V::zero();
  if (dx != nullptr && !dx_first) dxv = ld(dx + i);
  for (int r = 0; r < R; ++r) {
    const VT wv = ld(wr[r] + i);
    const VT vv = ld(vr[r] + i);
    dxv = V::fma(wv, dyv[r], dxv);
    const VT lg = V::mul(vlr, V::mul(dyv[r], xv));
    const VT vn = V::sub(V::mul(vmu, vv), lg);
    const VT wn = V::sub(V::fma(vmu, vn, wv), lg);
    st(vr[r] + i, vn);
    st(wr[r] + i, wn);
    am[r] = V::max(am[r], V::abs(wn));
  }
  if (dx != nullptr) st(dx + i, dxv);
}

template <int R>
void dbw_rows(int in, int o, int c0, int c1, const float* x, const float* dy, float* w, float* v,
              float* dx, VT vlr, VT vmu, float* absmax) {
  float* wr[R];
  float* vr[R];
  VT dyv[R];
  VT am[R];
  for (int r = 0; r < R; ++r) {
    wr[r] = w + ptrdiff_t(o + r) * in;
    vr[r] = v + ptrdiff_t(o + r) * in;
    dyv[r] = V::set1(dy[o + r]);
    am[r] = V::zero();
  }
  const bool first = o == 0;
  int i = c0;
  for (; i + W <= c1; i += W) dbw_step<R, true>(i, W, x, dx, first, wr, vr, dyv, am, vlr, vmu);
  if (i < c1) dbw_step<R, false>(i, c1 - i, x, dx, first, wr, vr, dyv, am, vlr, vmu);
  if (absmax != nullptr)
    for (int r = 0; r < R; ++r) absmax[o + r] = std::max(absmax[o + r], V::hmax(am[r]));
}

void dense_backward_sgd(int in, int out, const float* x, const float* dy, float* w, float* v,
                        float* dx, float lr, float mu, float* absmax, Range cols) {
  const VT vlr = V::set1(lr), vmu = V::set1(mu);
  for (int c0 = cols.begin; c0 < cols.end; c0 += kDbChunk) {
    const int c1 = std::min(cols.end, c0 + kDbChunk);
    int o = 0;
    for (; o + kDbRows <= out; o += kDbRows)
      dbw_rows<kDbRows>(in, o, c0, c1, x, dy, w, v, dx, vlr, vmu, absmax);
    for (; o < out; ++o) dbw_rows<1>(in, o, c0, c1, x, dy, w, v, dx, vlr, vmu, absmax);
    if (out == 0 && dx != nullptr)
      for (int i = c0; i < c1; ++i) dx[i] = 0.0f;
  }
}

void sgd_nesterov(const float* g, float* w, float* v, float lr, float mu, Range range) {
  const VT vlr = V::set1(lr), vmu = V::set1(mu);
  const auto step = [&](VT gv, VT wv, VT vv, VT& wn, VT& vn) {
    const VT lg = V::mul(vlr, gv);
    vn = V::sub(V::mul(vmu, vv), lg);
    wn = V::sub(V::fma(vmu, vn, wv), lg);
  };
  int i = range.begin;
  for (; i + W <= range.end; i += W) {
    VT wn, vn;
    step(V::load(g + i), V::load(w + i), V::load(v + i), wn, vn);
    V::store(v + i, vn);
    V::store(w + i, wn);
  }
  if (i < range.end) {
    const int n = range.end - i;
    VT wn, vn;
    step(V::load_n(g + i, n), V::load_n(w + i, n), V::load_n(v + i, n), wn, vn);
    V::store_n(v + i, vn, n);
    V::store_n(w + i, wn, n);
  }
}

// -------------------------------------------------------------------------------------------
// conv3x3 weight gradient: for each output row, for each (ky, block of K input channels, block
// of NV*W output channels) a sweep along the row with acc[kx][k][v] in registers, added to dw.
// -------------------------------------------------------------------------------------------

template <int NV, int K>
BCNAV_NN_INLINE void bww_sweep(const float* in_row, int in_c, const float* dout_row, int out_c,
                               int out_w, float* dwp, bool first) {
  VT acc[3][K][NV];
  const ptrdiff_t kxs = ptrdiff_t(in_c) * out_c;
  for (int kx = 0; kx < 3; ++kx)
    for (int k = 0; k < K; ++k)
      for (int v = 0; v < NV; ++v)
        acc[kx][k][v] = first ? V::zero() : V::load(dwp + kx * kxs + ptrdiff_t(k) * out_c + v * W);
  for (int x = 0; x < out_w; ++x) {
    VT dv[NV];
    for (int v = 0; v < NV; ++v) dv[v] = V::load(dout_row + ptrdiff_t(x) * out_c + v * W);
    for (int kx = 0; kx < 3; ++kx)
      for (int k = 0; k < K; ++k) {
        const VT xv = V::set1(in_row[ptrdiff_t(x + kx) * in_c + k]);
        for (int v = 0; v < NV; ++v) acc[kx][k][v] = V::fma(xv, dv[v], acc[kx][k][v]);
      }
  }
  for (int kx = 0; kx < 3; ++kx)
    for (int k = 0; k < K; ++k)
      for (int v = 0; v < NV; ++v)
        V::store(dwp + kx * kxs + ptrdiff_t(k) * out_c + v * W, acc[kx][k][v]);
}

template <int NV, int K>
void bww_k(int k, const float* in_row, int in_c, const float* dout_row, int out_c, int out_w,
           float* dwp, bool first) {
  if constexpr (K > 1) {
    if (k < K) {
      bww_k<NV, K - 1>(k, in_row, in_c, dout_row, out_c, out_w, dwp, first);
      return;
    }
  }
  bww_sweep<NV, K>(in_row, in_c, dout_row, out_c, out_w, dwp, first);
}

template <int NV>
void bww_nv(int nv, const float* in_row, int in_c, const float* dout_row, int out_c, int out_w,
            float* dwp, bool first, int ci0) {
  if constexpr (NV > 1) {
    if (nv < NV) {
      bww_nv<NV - 1>(nv, in_row, in_c, dout_row, out_c, out_w, dwp, first, ci0);
      return;
    }
  }
  bww_k<NV, kBwK>(std::min(kBwK, in_c - ci0), in_row, in_c, dout_row, out_c, out_w, dwp, first);
}

void conv3x3_backward_weights(const ConvGeom& g, const float* in, const float* d_out, float* dw,
                              float* db, Range out_rows) {
  assert(g.out_c % 16 == 0 && g.in_c >= 1);
  const int ow = g.out_w();
  if (out_rows.size() <= 0) {
    for (ptrdiff_t i = 0; i < ptrdiff_t(9) * g.in_c * g.out_c; ++i) dw[i] = 0.0f;
    for (int i = 0; i < g.out_c; ++i) db[i] = 0.0f;
    return;
  }
  for (int y = out_rows.begin; y < out_rows.end; ++y) {
    const bool first = y == out_rows.begin;
    const float* drow = d_out + ptrdiff_t(y) * ow * g.out_c;
    for (int cb = 0; cb < g.out_c; cb += kBwNV * W) {
      const int nv = std::min(kBwNV, (g.out_c - cb) / W);
      for (int ky = 0; ky < 3; ++ky) {
        const float* irow = in + ptrdiff_t(y + ky) * g.in_w * g.in_c;
        for (int ci0 = 0; ci0 < g.in_c; ci0 += kBwK)
          bww_nv<kBwNV>(nv, irow + ci0, g.in_c, drow + cb, g.out_c, ow,
                        dw + (ptrdiff_t(ky) * 3 * g.in_c + ci0) * g.out_c + cb, first, ci0);
      }
    }
    for (int c0 = 0; c0 < g.out_c; c0 += W) {
      VT s = first ? V::zero() : V::load(db + c0);
      for (int x = 0; x < ow; ++x) s = V::add(s, V::load(drow + ptrdiff_t(x) * g.out_c + c0));
      V::store(db + c0, s);
    }
  }
}

// -------------------------------------------------------------------------------------------
// conv3x3 input gradient: input channels in lanes. The weights of a block of input channels
// and a chunk of kBdCo output channels are transposed to wt[ky*3+kx][co][ci] on the stack;
// d_in accumulates the chunks in ascending order.
// -------------------------------------------------------------------------------------------

constexpr int kBdCo = 32;
constexpr int kBdLanes = kBdNV * W;

// acc over the taps of pixel (y, x0 + c), c < PC; interior tiles skip the bounds checks (every
// tap inside), border pixels (PC == 1, Check) test each tap. The order of the terms is the same.
template <int NV, int PC, bool Check>
BCNAV_NN_INLINE void bd_tile(const ConvGeom& g, const float* d_out, const float* wt, int nco,
                             int c0, int y, int x0, float* dinp, bool first) {
  const int oh = g.out_h(), ow = g.out_w();
  VT acc[PC][NV];
  for (int c = 0; c < PC; ++c)
    for (int v = 0; v < NV; ++v)
      acc[c][v] = first ? V::zero() : V::load(dinp + ptrdiff_t(c) * g.in_c + v * W);
  for (int ky = 0; ky < 3; ++ky)
    for (int kx = 0; kx < 3; ++kx) {
      const int oy = y - ky, ox = x0 - kx;
      if (Check && (oy < 0 || oy >= oh || ox < 0 || ox >= ow)) continue;
      const float* src = d_out + (ptrdiff_t(oy) * ow + ox) * g.out_c + c0;
      const float* wk = wt + ptrdiff_t(ky * 3 + kx) * kBdCo * kBdLanes;
      for (int co = 0; co < nco; ++co) {
        VT wv[NV];
        for (int v = 0; v < NV; ++v) wv[v] = V::load(wk + ptrdiff_t(co) * kBdLanes + v * W);
        for (int c = 0; c < PC; ++c) {
          const VT dv = V::set1(src[ptrdiff_t(c) * g.out_c + co]);
          for (int v = 0; v < NV; ++v) acc[c][v] = V::fma(dv, wv[v], acc[c][v]);
        }
      }
    }
  for (int c = 0; c < PC; ++c)
    for (int v = 0; v < NV; ++v) V::store(dinp + ptrdiff_t(c) * g.in_c + v * W, acc[c][v]);
}

template <int NV, int PC>
void bd_cols(int n, const ConvGeom& g, const float* d_out, const float* wt, int nco, int c0, int y,
             int x0, float* dinp, bool first) {
  if constexpr (PC > 1) {
    if (n < PC) {
      bd_cols<NV, PC - 1>(n, g, d_out, wt, nco, c0, y, x0, dinp, first);
      return;
    }
  }
  bd_tile<NV, PC, false>(g, d_out, wt, nco, c0, y, x0, dinp, first);
}

template <int NV>
void bd_block(const ConvGeom& g, const float* d_out, const float* wt, int nco, int c0, int cb,
              float* d_in, Range in_rows) {
  const bool first = c0 == 0;
  const int oh = g.out_h(), ow = g.out_w();
  for (int y = in_rows.begin; y < in_rows.end; ++y) {
    float* drow = d_in + ptrdiff_t(y) * g.in_w * g.in_c + cb;
    const bool inner_row = y >= 2 && y < oh;
    const int xa = inner_row ? std::min(2, g.in_w) : g.in_w;  // border columns [0, xa)
    const int xb = inner_row ? std::max(ow, xa) : g.in_w;     // interior [xa, xb)
    for (int x = 0; x < xa; ++x)
      bd_tile<NV, 1, true>(g, d_out, wt, nco, c0, y, x, drow + ptrdiff_t(x) * g.in_c, first);
    for (int x = xa; x < xb; x += kBdPC)
      bd_cols<NV, kBdPC>(std::min(kBdPC, xb - x), g, d_out, wt, nco, c0, y, x,
                         drow + ptrdiff_t(x) * g.in_c, first);
    for (int x = xb; x < g.in_w; ++x)
      bd_tile<NV, 1, true>(g, d_out, wt, nco, c0, y, x, drow + ptrdiff_t(x) * g.in_c, first);
  }
}

template <int NV>
void bd_nv(int nv, const ConvGeom& g, const float* d_out, const float* wt, int nco, int c0, int cb,
           float* d_in, Range in_rows) {
  if constexpr (NV > 1) {
    if (nv < NV) {
      bd_nv<NV - 1>(nv, g, d_out, wt, nco, c0, cb, d_in, in_rows);
      return;
    }
  }
  bd_block<NV>(g, d_out, wt, nco, c0, cb, d_in, in_rows);
}

void conv3x3_backward_data(const ConvGeom& g, const float* d_out, const float* w, float* d_in,
                           Range in_rows) {
  assert(g.out_c % 16 == 0 && g.in_c % 16 == 0);
  if (in_rows.size() <= 0) return;
  alignas(64) float wt[9 * kBdCo * kBdLanes];
  for (int cb = 0; cb < g.in_c; cb += kBdLanes) {
    const int lanes = std::min(kBdLanes, g.in_c - cb);
    for (int c0 = 0; c0 < g.out_c; c0 += kBdCo) {
      const int nco = std::min(kBdCo, g.out_c - c0);
      for (int k = 0; k < 9; ++k)
        for (int co = 0; co < nco; ++co)
          for (int l = 0; l < lanes; ++l)
            wt[(k * kBdCo + co) * kBdLanes + l] =
                w[(ptrdiff_t(k) * g.in_c + cb + l) * g.out_c + c0 + co];
      bd_nv<kBdNV>(lanes / W, g, d_out, wt, nco, c0, cb, d_in, in_rows);
    }
  }
}

// The largest of abs_or_not(v[i]) over the range, starting from `init`; four independent
// maxima so the loop is not bound by max's latency.
template <bool kAbs>
float max_over(const float* v, Range range, float init) {
  const auto f = [](VT x) { return kAbs ? V::abs(x) : x; };
  const VT start = V::set1(init);
  VT m0 = start, m1 = start, m2 = start, m3 = start;
  int i = range.begin;
  for (; i + 4 * W <= range.end; i += 4 * W) {
    m0 = V::max(m0, f(V::load(v + i)));
    m1 = V::max(m1, f(V::load(v + i + W)));
    m2 = V::max(m2, f(V::load(v + i + 2 * W)));
    m3 = V::max(m3, f(V::load(v + i + 3 * W)));
  }
  for (; i + W <= range.end; i += W) m0 = V::max(m0, f(V::load(v + i)));
  float m = V::hmax(V::max(V::max(m0, m1), V::max(m2, m3)));
  for (; i < range.end; ++i) {
    const float x = kAbs ? (v[i] < 0.0f ? -v[i] : v[i]) : v[i];
    m = x > m ? x : m;
  }
  return m;
}

float max_value(const float* v, Range range) {
  return max_over<false>(v, range, -__builtin_huge_valf());
}

float max_abs(const float* v, Range range) {
  return max_over<true>(v, range, 0.0f);
}

constexpr FloatKernels make_kernels(const char* name) {
  return FloatKernels{name,
                      conv3x3_relu,
                      conv3x3_relu_pool,
                      maxpool2x2,
                      dense,
                      maxpool2x2_relu_backward,
                      conv3x3_backward_weights,
                      conv3x3_backward_data,
                      dense_backward_sgd,
                      sgd_nesterov,
                      max_value,
                      max_abs};
}

#undef BCNAV_NN_INLINE
