// The ConvNet kernels as plain loops, summing in double: what the fast kernels are tested
// against (tests/unit/nn/convnet). Written to be obviously right, not fast.
#include <vector>

#include "firmware_like/nn/convnet/conv_kernels.hpp"

namespace bcnav::fw::nn {

namespace {

// Calls f(oy, ox, iy, ix, ky, kx) for every output pixel and each tap inside the input.
template <class F>
void for_each_tap(const ConvS2Geom& g, F&& f) {
  for (int oy = 0; oy < g.out_h(); ++oy) {
    for (int ox = 0; ox < g.out_w(); ++ox) {
      for (int ky = 0; ky < 3; ++ky) {
        const int iy = 2 * oy - 1 + ky;
        if (iy < 0 || iy >= g.in_h) continue;
        for (int kx = 0; kx < 3; ++kx) {
          const int ix = 2 * ox - 1 + kx;
          if (ix < 0 || ix >= g.in_w) continue;
          f(oy, ox, iy, ix, ky, kx);
        }
      }
    }
  }
}

std::size_t at(int y, int x, int w, int c, int channels) {
  return (std::size_t(y) * w + x) * channels + c;
}

std::size_t w_at(int ky, int kx, int ci, int co, const ConvS2Geom& g) {
  return ((std::size_t(ky) * 3 + kx) * g.in_c + ci) * g.out_c + co;
}

void forward(const ConvS2Geom& g, const float* in, const float* w, float* out) {
  for (int oy = 0; oy < g.out_h(); ++oy) {
    for (int ox = 0; ox < g.out_w(); ++ox) {
      for (int co = 0; co < g.out_c; ++co) {
        double s = 0.0;
        for (int ky = 0; ky < 3; ++ky) {
          for (int kx = 0; kx < 3; ++kx) {
            const int iy = 2 * oy - 1 + ky, ix = 2 * ox - 1 + kx;
            if (iy < 0 || iy >= g.in_h || ix < 0 || ix >= g.in_w) continue;
            for (int ci = 0; ci < g.in_c; ++ci) {
              s += double(in[at(iy, ix, g.in_w, ci, g.in_c)]) * w[w_at(ky, kx, ci, co, g)];
            }
          }
        }
        out[at(oy, ox, g.out_w(), co, g.out_c)] = static_cast<float>(s);
      }
    }
  }
}

void backward_data(const ConvS2Geom& g, const float* d_out, const float* w_t, float* d_in) {
  std::vector<double> acc(std::size_t(g.in_h) * g.in_w * g.in_c, 0.0);
  for_each_tap(g, [&](int oy, int ox, int iy, int ix, int ky, int kx) {
    for (int co = 0; co < g.out_c; ++co) {
      const double d = d_out[at(oy, ox, g.out_w(), co, g.out_c)];
      for (int ci = 0; ci < g.in_c; ++ci) {
        const float wv = w_t[((std::size_t(ky) * 3 + kx) * g.out_c + co) * g.in_c + ci];
        acc[at(iy, ix, g.in_w, ci, g.in_c)] += d * wv;
      }
    }
  });
  for (std::size_t i = 0; i < acc.size(); ++i) d_in[i] = static_cast<float>(acc[i]);
}

void backward_weights(const ConvS2Geom& g, const float* in, const float* d_out, float* dw) {
  std::vector<double> acc(std::size_t(9) * g.in_c * g.out_c, 0.0);
  for_each_tap(g, [&](int oy, int ox, int iy, int ix, int ky, int kx) {
    for (int ci = 0; ci < g.in_c; ++ci) {
      const double x = in[at(iy, ix, g.in_w, ci, g.in_c)];
      for (int co = 0; co < g.out_c; ++co) {
        acc[w_at(ky, kx, ci, co, g)] += x * d_out[at(oy, ox, g.out_w(), co, g.out_c)];
      }
    }
  });
  for (std::size_t i = 0; i < acc.size(); ++i) dw[i] += static_cast<float>(acc[i]);
}

}  // namespace

void transpose_weights(const ConvS2Geom& g, const float* w, float* w_t) {
  for (int k = 0; k < 9; ++k) {
    const float* src = w + std::size_t(k) * g.in_c * g.out_c;
    float* dst = w_t + std::size_t(k) * g.in_c * g.out_c;
    for (int ci = 0; ci < g.in_c; ++ci) {
      for (int co = 0; co < g.out_c; ++co)
        dst[std::size_t(co) * g.in_c + ci] = src[std::size_t(ci) * g.out_c + co];
    }
  }
}

const ConvKernels& conv_kernels_reference() {
  static const ConvKernels k{"reference", forward, backward_data, backward_weights};
  return k;
}

const ConvKernels& conv_kernels_for(Isa isa) {
  if (isa != Isa::kPortable) return conv_kernels_avx2();
  return conv_kernels_portable();
}

}  // namespace bcnav::fw::nn
