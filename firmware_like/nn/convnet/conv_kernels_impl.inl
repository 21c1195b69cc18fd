// The fast ConvNet kernels, written once over a small vector type V and included by
// conv_kernels_portable.cpp (SSE2-sized GCC vectors) and conv_kernels_avx2.cpp (AVX2 + FMA
// intrinsics) INSIDE an anonymous namespace, so each ISA's code has internal linkage. Not a
// header of its own: the including file provides, before the #include,
//
//   struct V {                      // one SIMD register of W floats
//     using T = ...; static constexpr int W = ...;
//     zero(), set1(f), load(p), store(p, t)    (unaligned)
//     fma(a, b, c) = a * b + c                 (fused where the ISA has it)
//     add(a, b)
//   };
//   constexpr int kFwdPixels, kFwdVectors;   // forward tile: output pixels x vectors of co
//   constexpr int kFwd3Pixels, kFwd3Vectors; // the same for the 3-channel first layer
//   constexpr int kBdPixels, kBdVectors;     // backward_data tile: input pixels x vectors of ci
//   constexpr int kBwRows, kBwVectors;       // backward_weights tile: weight rows x vectors of co
//   constexpr int kBw3Vectors;               // the same with 3 rows (the 3-channel first layer)
//   constexpr int kSmallPixels;              // forward and backward_data tile of small maps
//
// and <algorithm>, <cstddef>. All three kernels are one register-blocked multiply-add,
// madd_tile: a tile of NA x NV accumulators (NA broadcast scalars, NV vectors of channels)
// summed over a run of t, each step loading NV vectors and broadcasting NA scalars:
//
//   forward           NA output pixels  x co;  t over (kx, ci) of one kernel row (or ci of a tap)
//   backward_data     NA input pixels   x ci;  t over co of each tap that reaches them
//   backward_weights  NA weight rows (ky, kx, ci) x co;  t over the output pixels of a row
//
// Every output element is summed in one fixed order for a given shape, so the same inputs give
// the same bits on every call (the order differs between ISAs and from the reference).
//
// Shape rules (ConvNetArch's check() enforces them): out_c a multiple of 16 (and of the tiles'
// channel blocks, which are 16 or less); backward_data also needs in_c a multiple of 16 (it is
// never called for the first layer, whose input is the image); in_c and out_c <= kMaxChannels.

#if defined(__GNUC__)
#define BCNAV_CONV_INLINE inline __attribute__((always_inline))
#else
#define BCNAV_CONV_INLINE inline
#endif

using VT = V::T;
using std::ptrdiff_t;
constexpr int W = V::W;
constexpr int kMaxChannels = 512;

// What a tap outside the input reads: a run of zeros as long as any reduction over channels.
alignas(64) const float kZeros[kMaxChannels] = {};

// acc[j][v] += sum over t < n of a[j][t * as] * b[t * bs + v * W].
template <int NA, int NV>
BCNAV_CONV_INLINE void madd_tile(int n, const float* const (&a)[NA], ptrdiff_t as, const float* b,
                                 ptrdiff_t bs, VT (&acc)[NA][NV]) {
  for (int t = 0; t < n; ++t) {
    VT wv[NV];
    for (int v = 0; v < NV; ++v) wv[v] = V::load(b + t * bs + v * W);
    for (int j = 0; j < NA; ++j) {
      const VT x = V::set1(a[j][t * as]);
      for (int v = 0; v < NV; ++v) acc[j][v] = V::fma(x, wv[v], acc[j][v]);
    }
  }
}

// The same with a step of its own per scalar row (0 for a row that reads kZeros).
template <int NA, int NV>
BCNAV_CONV_INLINE void madd_tile_stepped(int n, const float* const (&a)[NA],
                                         const ptrdiff_t (&as)[NA], const float* b, ptrdiff_t bs,
                                         VT (&acc)[NA][NV]) {
  for (int t = 0; t < n; ++t) {
    VT wv[NV];
    for (int v = 0; v < NV; ++v) wv[v] = V::load(b + t * bs + v * W);
    for (int j = 0; j < NA; ++j) {
      const VT x = V::set1(a[j][t * as[j]]);
      for (int v = 0; v < NV; ++v) acc[j][v] = V::fma(x, wv[v], acc[j][v]);
    }
  }
}

template <int NA, int NV>
BCNAV_CONV_INLINE void zero_tile(VT (&acc)[NA][NV]) {
  for (int j = 0; j < NA; ++j)
    for (int v = 0; v < NV; ++v) acc[j][v] = V::zero();
}

// ---------------------------------------------------------------------------------------------
// forward: tiles of NA output pixels (consecutive in the flattened map, so a tile may wrap to the
// next row) x NV vectors of output channels. For each kernel row ky the three taps kx of a pixel
// read 3 * in_c consecutive input floats and the weights' rows (ky, kx, ci) are consecutive too,
// so a tile whose pixels are all inside the input is one run of 3 * in_c; a tile touching the
// padding runs tap by tap, with kZeros for the taps outside. CI > 0: in_c known at compile time
// (the first layer's 3).
// ---------------------------------------------------------------------------------------------

template <int CI, int NA, int NV>
void forward_t(const bcnav::fw::nn::ConvS2Geom& g, const float* in, const float* w, float* out) {
  constexpr int CB = NV * W;
  const int oh = g.out_h(), ow = g.out_w(), co_n = g.out_c;
  const int ci_n = CI > 0 ? CI : g.in_c;
  const int pixels = oh * ow;
  const ptrdiff_t tap = ptrdiff_t(ci_n) * co_n;  // weights of one tap
  for (int co0 = 0; co0 < co_n; co0 += CB) {
    int y0 = 0, x0 = 0;  // the first pixel of the tile, kept without divisions
    for (int p0 = 0; p0 < pixels; p0 += NA) {
      int oy[NA], ox[NA];
      bool live[NA];
      int ty = y0, tx = x0;
      for (int j = 0; j < NA; ++j) {
        live[j] = p0 + j < pixels;
        oy[j] = live[j] ? ty : 0;
        ox[j] = live[j] ? tx : 0;
        if (++tx == ow) tx = 0, ++ty;
      }
      y0 = ty, x0 = tx;
      VT acc[NA][NV];
      zero_tile(acc);
      for (int ky = 0; ky < 3; ++ky) {
        const float* wk = w + ptrdiff_t(ky) * 3 * tap + co0;
        bool inside = true;
        for (int j = 0; j < NA; ++j) {
          const int iy = 2 * oy[j] - 1 + ky, ix = 2 * ox[j] - 1;
          inside = inside && live[j] && iy >= 0 && iy < g.in_h && ix >= 0 && ix + 2 < g.in_w;
        }
        if (inside) {
          const float* a[NA];
          for (int j = 0; j < NA; ++j) {
            a[j] = in + (ptrdiff_t(2 * oy[j] - 1 + ky) * g.in_w + (2 * ox[j] - 1)) * ci_n;
          }
          madd_tile<NA, NV>(3 * ci_n, a, 1, wk, co_n, acc);
          continue;
        }
        for (int kx = 0; kx < 3; ++kx) {
          const float* a[NA];
          bool any = false;
          for (int j = 0; j < NA; ++j) {
            const int iy = 2 * oy[j] - 1 + ky, ix = 2 * ox[j] - 1 + kx;
            const bool ok = live[j] && iy >= 0 && iy < g.in_h && ix >= 0 && ix < g.in_w;
            a[j] = ok ? in + (ptrdiff_t(iy) * g.in_w + ix) * ci_n : kZeros;
            any = any || ok;
          }
          if (any) madd_tile<NA, NV>(ci_n, a, 1, wk + kx * tap, co_n, acc);
        }
      }
      for (int j = 0; j < NA; ++j) {
        if (!live[j]) continue;
        float* o = out + ptrdiff_t(p0 + j) * co_n + co0;
        for (int v = 0; v < NV; ++v) V::store(o + v * W, acc[j][v]);
      }
    }
  }
}

// A small map whose pixel count the tile does not divide (4 or 16 pixels against 6) takes the
// tile of kSmallPixels, so no slot of it is wasted.
bool small_map(int pixels, int tile) {
  return pixels <= 16 && pixels % tile != 0 && pixels % kSmallPixels == 0;
}

void forward(const bcnav::fw::nn::ConvS2Geom& g, const float* in, const float* w, float* out) {
  if (g.in_c == 3 && g.out_c % (kFwd3Vectors * W) == 0) {
    forward_t<3, kFwd3Pixels, kFwd3Vectors>(g, in, w, out);
  } else if (g.in_c == 3) {
    forward_t<3, kFwdPixels, kFwdVectors>(g, in, w, out);
  } else if (small_map(g.out_h() * g.out_w(), kFwdPixels)) {
    forward_t<0, kSmallPixels, kFwdVectors>(g, in, w, out);
  } else {
    forward_t<0, kFwdPixels, kFwdVectors>(g, in, w, out);
  }
}

// ---------------------------------------------------------------------------------------------
// backward_data: with stride 2 the input pixels fall into four parity classes (iy, ix even or
// odd); within a class every pixel is reached by the same taps - ky = 1 for an even row, ky = 0
// and 2 for an odd one, likewise kx - from output pixels at fixed offsets, so each class is a
// small dense convolution of d_out. Tiles of NA pixels of one class (consecutive in the class's
// flattened grid) x NV vectors of input channels, one run over co per tap.
// ---------------------------------------------------------------------------------------------

template <int NA>
void backward_data_t(const bcnav::fw::nn::ConvS2Geom& g, const float* d_out, const float* w_t,
                     float* d_in) {
  constexpr int NV = kBdVectors, CB = NV * W;
  const int oh = g.out_h(), ow = g.out_w(), ci_n = g.in_c, co_n = g.out_c;
  const ptrdiff_t tap = ptrdiff_t(co_n) * ci_n;
  for (int py = 0; py < 2; ++py) {
    for (int px = 0; px < 2; ++px) {
      const int rows = (g.in_h - py + 1) / 2, cols = (g.in_w - px + 1) / 2;
      if (rows <= 0 || cols <= 0) continue;
      // Taps of this class: (k, dy) with oy = row + dy; (k, dx) likewise.
      int kys[2], dys[2], ny = 0, kxs[2], dxs[2], nx = 0;
      if (py == 0) {
        kys[ny] = 1, dys[ny++] = 0;
      } else {
        kys[ny] = 0, dys[ny++] = 1;
        kys[ny] = 2, dys[ny++] = 0;
      }
      if (px == 0) {
        kxs[nx] = 1, dxs[nx++] = 0;
      } else {
        kxs[nx] = 0, dxs[nx++] = 1;
        kxs[nx] = 2, dxs[nx++] = 0;
      }
      const int count = rows * cols;
      int y0 = 0, x0 = 0;  // the first pixel of the tile, kept without divisions
      for (int q0 = 0; q0 < count; q0 += NA) {
        int qy[NA], qx[NA];
        bool live[NA];
        int ty = y0, tx = x0;
        for (int j = 0; j < NA; ++j) {
          live[j] = q0 + j < count;
          qy[j] = live[j] ? ty : 0;
          qx[j] = live[j] ? tx : 0;
          if (++tx == cols) tx = 0, ++ty;
        }
        y0 = ty, x0 = tx;
        // The gradient rows each pixel reads, per tap (kZeros outside the output).
        const float* src[4][NA];
        const float* wk[4];
        int taps = 0;
        for (int a = 0; a < ny; ++a) {
          for (int b = 0; b < nx; ++b) {
            bool any = false;
            for (int j = 0; j < NA; ++j) {
              const int y = qy[j] + dys[a], x = qx[j] + dxs[b];
              const bool ok = live[j] && y < oh && x < ow;
              src[taps][j] = ok ? d_out + (ptrdiff_t(y) * ow + x) * co_n : kZeros;
              any = any || ok;
            }
            if (!any) continue;
            wk[taps++] = w_t + ptrdiff_t(kys[a] * 3 + kxs[b]) * tap;
          }
        }
        for (int ci0 = 0; ci0 < ci_n; ci0 += CB) {
          VT acc[NA][NV];
          zero_tile(acc);
          for (int t = 0; t < taps; ++t) {
            madd_tile<NA, NV>(co_n, src[t], 1, wk[t] + ci0, ci_n, acc);
          }
          for (int j = 0; j < NA; ++j) {
            if (!live[j]) continue;
            const int iy = 2 * qy[j] + py, ix = 2 * qx[j] + px;
            float* d = d_in + (ptrdiff_t(iy) * g.in_w + ix) * ci_n + ci0;
            for (int v = 0; v < NV; ++v) V::store(d + v * W, acc[j][v]);
          }
        }
      }
    }
  }
}

void backward_data(const bcnav::fw::nn::ConvS2Geom& g, const float* d_out, const float* w_t,
                   float* d_in) {
  // The parity classes are about a quarter of the input each.
  const int quarter = ((g.in_h + 1) / 2) * ((g.in_w + 1) / 2);
  if (small_map(quarter, kBdPixels)) {
    backward_data_t<kSmallPixels>(g, d_out, w_t, d_in);
  } else {
    backward_data_t<kBdPixels>(g, d_out, w_t, d_in);
  }
}

// ---------------------------------------------------------------------------------------------
// backward_weights: dw is a (9 in_c) x out_c matrix whose row r = (ky * 3 + kx) * in_c + ci is
// the sum over output pixels of in[2oy-1+ky][2ox-1+kx][ci] * d_out[oy][ox][:]. Tiles of NA
// consecutive rows x NV vectors of output channels. For a group of NA rows the output pixels are
// cut once into at most nine runs, and every channel block of the group sums over that list:
// the rectangle of pixels whose taps (of these rows) are all inside the input, as one 2-D run
// (row pointers stepping 2 in_c per pixel and 2 in_w in_c per output row); the at most two
// output rows and two columns around it at the padding, each a 1-D run in which every row either
// steps along the input or reads kZeros (step 0); and the corners between those, pixel by pixel.
// Rows past the last (9 in_c not a multiple of NA) are computed on row 0's input and dropped.
// ---------------------------------------------------------------------------------------------

template <int NA>
struct WeightRun {
  int nx = 0, ny = 1;       // pixels along x, output rows (ny > 1 only for the 2-D run)
  bool rect = false;        // the 2-D run: every row steps the same (else each its own, 1-D)
  ptrdiff_t grad = 0;       // offset of the first pixel's gradient row in d_out
  ptrdiff_t grad_step = 0;  // 1-D: gradient step per pixel
  const float* a[NA];
  ptrdiff_t as[NA];  // 1-D: input step per pixel, per row
};

template <int NA, int NV>
void backward_weights_t(const bcnav::fw::nn::ConvS2Geom& g, const float* in, const float* d_out,
                        float* dw) {
  constexpr int CB = NV * W;
  const int oh = g.out_h(), ow = g.out_w(), ci_n = g.in_c, co_n = g.out_c;
  const int rows = 9 * ci_n;
  const ptrdiff_t pixel_step = 2 * ptrdiff_t(ci_n), row_step = 2 * ptrdiff_t(g.in_w) * ci_n;
  const ptrdiff_t grad_row = ptrdiff_t(ow) * co_n;
  int next_k = 0, next_c = 0;  // the tap and channel of row r0, kept without divisions
  for (int r0 = 0; r0 < rows; r0 += NA) {
    int ky[NA], kx[NA];
    ptrdiff_t off[NA];  // from the input pixel (2oy-1, 2ox-1) of the tap (0, 0)
    int ky_min = 2, ky_max = 0, kx_min = 2, kx_max = 0;
    for (int j = 0; j < NA; ++j) {
      const bool live = r0 + j < rows;
      const int k = live ? next_k : 0, c = live ? next_c : 0;
      ky[j] = k / 3;
      kx[j] = k - 3 * ky[j];
      off[j] = (ptrdiff_t(ky[j]) * g.in_w + kx[j]) * ci_n + c;
      ky_min = std::min(ky_min, ky[j]), ky_max = std::max(ky_max, ky[j]);
      kx_min = std::min(kx_min, kx[j]), kx_max = std::max(kx_max, kx[j]);
      if (live && ++next_c == ci_n) {
        next_c = 0;
        ++next_k;
      }
    }
    // [y_lo, y_hi) x [x_lo, x_hi): every tap of the group inside the input (y_hi >= y_lo).
    const int y_lo = ky_min == 0 ? 1 : 0, x_lo = kx_min == 0 ? 1 : 0;
    const int y_hi = std::max(y_lo, std::min(oh, (g.in_h - ky_max) / 2 + 1));
    const int x_hi = std::max(x_lo, std::min(ow, (g.in_w - kx_max) / 2 + 1));
    auto inside = [&](int j, int oy, int ox) {
      const int iy = 2 * oy - 1 + ky[j], ix = 2 * ox - 1 + kx[j];
      return iy >= 0 && iy < g.in_h && ix >= 0 && ix < g.in_w;
    };
    // Offsets, not pointers, until a row is known to be inside the input.
    auto at = [&](int j, int oy, int ox) {
      return in + ((ptrdiff_t(2 * oy - 1) * g.in_w + (2 * ox - 1)) * ci_n + off[j]);
    };
    WeightRun<NA> runs[9];
    int count = 0;
    // A 1-D run of n pixels from (oy, ox), each step (dy, dx); row j valid iff valid(j).
    auto line = [&](int oy, int ox, int n, int dy, int dx, auto&& valid) {
      if (n <= 0) return;
      WeightRun<NA>& run = runs[count++];
      run.nx = n;
      run.grad = (ptrdiff_t(oy) * ow + ox) * co_n;
      run.grad_step = dy * grad_row + dx * ptrdiff_t(co_n);
      for (int j = 0; j < NA; ++j) {
        const bool ok = valid(j);
        run.a[j] = ok ? at(j, oy, ox) : kZeros;
        run.as[j] = ok ? dy * row_step + dx * pixel_step : 0;
      }
    };
    if (y_hi > y_lo && x_hi > x_lo) {
      WeightRun<NA>& run = runs[count++];
      run.nx = x_hi - x_lo;
      run.ny = y_hi - y_lo;
      run.rect = true;
      run.grad = (ptrdiff_t(y_lo) * ow + x_lo) * co_n;
      for (int j = 0; j < NA; ++j) run.a[j] = at(j, y_lo, x_lo);
    }
    for (int oy = 0; oy < oh; ++oy) {
      if (oy == y_lo) oy = y_hi;  // the rows above and below the rectangle
      if (oy >= oh) break;
      line(oy, x_lo, x_hi - x_lo, 0, 1, [&](int j) { return inside(j, oy, x_lo); });
      for (int ox = 0; ox < ow; ++ox) {
        if (ox == x_lo) ox = x_hi;
        if (ox >= ow) break;
        line(oy, ox, 1, 0, 1, [&](int j) { return inside(j, oy, ox); });
      }
    }
    for (int ox = 0; ox < ow; ++ox) {  // the columns left and right of it
      if (ox == x_lo) ox = x_hi;
      if (ox >= ow) break;
      line(y_lo, ox, y_hi - y_lo, 1, 0, [&](int j) { return inside(j, y_lo, ox); });
    }
    for (int co0 = 0; co0 < co_n; co0 += CB) {
      VT acc[NA][NV];
      zero_tile(acc);
      for (int i = 0; i < count; ++i) {
        const WeightRun<NA>& run = runs[i];
        const float* grad = d_out + run.grad + co0;
        if (run.rect) {
          for (int y = 0; y < run.ny; ++y) {
            const float* a[NA];
            for (int j = 0; j < NA; ++j) a[j] = run.a[j] + y * row_step;
            madd_tile<NA, NV>(run.nx, a, pixel_step, grad + y * grad_row, co_n, acc);
          }
        } else {
          madd_tile_stepped<NA, NV>(run.nx, run.a, run.as, grad, run.grad_step, acc);
        }
      }
      for (int j = 0; j < NA && r0 + j < rows; ++j) {
        float* d = dw + ptrdiff_t(r0 + j) * co_n + co0;
        for (int v = 0; v < NV; ++v) V::store(d + v * W, V::add(V::load(d + v * W), acc[j][v]));
      }
    }
  }
}

// A map of at most kSmallMap output pixels: each pixel its own run, the row pointers (kZeros
// for taps outside) cut once per group of rows, then one pass over the pixels per channel block.
constexpr int kSmallMap = 8;  // measured: gathering wins at 4 pixels (2 x 2), loses at 16

template <int NA, int NV>
void backward_weights_small(const bcnav::fw::nn::ConvS2Geom& g, const float* in, const float* d_out,
                            float* dw) {
  constexpr int CB = NV * W;
  const int oh = g.out_h(), ow = g.out_w(), ci_n = g.in_c, co_n = g.out_c;
  const int rows = 9 * ci_n, pixels = oh * ow;
  const float* a[kSmallMap][NA];
  int next_k = 0, next_c = 0;  // the tap and channel of row r0, kept without divisions
  for (int r0 = 0; r0 < rows; r0 += NA) {
    int ky[NA], kx[NA], c[NA];
    for (int j = 0; j < NA; ++j) {
      const bool live = r0 + j < rows;
      const int k = live ? next_k : 0;
      c[j] = live ? next_c : 0;
      ky[j] = k / 3;
      kx[j] = k - 3 * ky[j];
      if (live && ++next_c == ci_n) {
        next_c = 0;
        ++next_k;
      }
    }
    for (int p = 0; p < pixels; ++p) {
      const int oy = p / ow, ox = p - oy * ow;
      for (int j = 0; j < NA; ++j) {
        const int iy = 2 * oy - 1 + ky[j], ix = 2 * ox - 1 + kx[j];
        const bool ok = iy >= 0 && iy < g.in_h && ix >= 0 && ix < g.in_w;
        a[p][j] = ok ? in + (ptrdiff_t(iy) * g.in_w + ix) * ci_n + c[j] : kZeros;
      }
    }
    for (int co0 = 0; co0 < co_n; co0 += CB) {
      VT acc[NA][NV];
      zero_tile(acc);
      for (int p = 0; p < pixels; ++p) {
        madd_tile<NA, NV>(1, a[p], 0, d_out + ptrdiff_t(p) * co_n + co0, 0, acc);
      }
      for (int j = 0; j < NA && r0 + j < rows; ++j) {
        float* d = dw + ptrdiff_t(r0 + j) * co_n + co0;
        for (int v = 0; v < NV; ++v) V::store(d + v * W, V::add(V::load(d + v * W), acc[j][v]));
      }
    }
  }
}

void backward_weights(const bcnav::fw::nn::ConvS2Geom& g, const float* in, const float* d_out,
                      float* dw) {
  if (g.in_c == 3 && g.out_c % (kBw3Vectors * W) == 0) {
    backward_weights_t<3, kBw3Vectors>(g, in, d_out, dw);
  } else if (g.out_h() * g.out_w() <= kSmallMap) {
    backward_weights_small<kBwRows, kBwVectors>(g, in, d_out, dw);
  } else {
    backward_weights_t<kBwRows, kBwVectors>(g, in, d_out, dw);
  }
}
