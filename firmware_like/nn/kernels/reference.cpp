// The reference float kernels: plain loops written to be obviously right. Sums are accumulated
// in double and rounded once, so the reference is at least as accurate as any fast kernel.
// This is the definition of correctness the other kernel tables are tested against.
#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <limits>

#include "firmware_like/nn/kernels/float_kernels.hpp"

namespace bcnav::fw::nn {
namespace {

using std::ptrdiff_t;

inline ptrdiff_t at3(int y, int x, int c, int w, int ch) {
  return (ptrdiff_t(y) * w + x) * ch + c;
}
// Conv weight index [ky][kx][ci][co].
inline ptrdiff_t wat(int ky, int kx, int ci, int co, int in_c, int out_c) {
  return ((ptrdiff_t(ky) * 3 + kx) * in_c + ci) * out_c + co;
}

float conv_at(const ConvGeom& g, const float* in, const float* w, const float* b, int y, int x,
              int co) {
  double s = 0.0;
  for (int ky = 0; ky < 3; ++ky)
    for (int kx = 0; kx < 3; ++kx)
      for (int ci = 0; ci < g.in_c; ++ci)
        s += double(in[at3(y + ky, x + kx, ci, g.in_w, g.in_c)]) *
             double(w[wat(ky, kx, ci, co, g.in_c, g.out_c)]);
  const float v = float(double(b[co]) + s);
  return v > 0.0f ? v : 0.0f;
}

void conv3x3_relu(const ConvGeom& g, const float* in, const float* w, const float* b, float* out,
                  Range rows) {
  for (int y = rows.begin; y < rows.end; ++y)
    for (int x = 0; x < g.out_w(); ++x)
      for (int co = 0; co < g.out_c; ++co)
        out[at3(y, x, co, g.out_w(), g.out_c)] = conv_at(g, in, w, b, y, x, co);
}

void conv3x3_relu_pool(const ConvGeom& g, const float* in, const float* w, const float* b,
                       float* conv_out, float* pooled, Range pooled_rows) {
  const int ow = g.out_w(), pw = g.pooled_w();
  for (int py = pooled_rows.begin; py < pooled_rows.end; ++py) {
    for (int px = 0; px < pw; ++px)
      for (int co = 0; co < g.out_c; ++co) {
        float m = 0.0f;  // ReLU outputs are >= 0
        for (int dy = 0; dy < 2; ++dy)
          for (int dx = 0; dx < 2; ++dx)
            m = std::max(m, conv_at(g, in, w, b, 2 * py + dy, 2 * px + dx, co));
        pooled[at3(py, px, co, pw, g.out_c)] = m;
      }
    if (conv_out != nullptr)
      for (int y = 2 * py; y < 2 * py + 2; ++y)
        for (int x = 0; x < ow; ++x)
          for (int co = 0; co < g.out_c; ++co)
            conv_out[at3(y, x, co, ow, g.out_c)] = conv_at(g, in, w, b, y, x, co);
  }
  if (conv_out != nullptr && pooled_rows.end == g.pooled_h() && g.out_h() % 2 == 1) {
    const int y = g.out_h() - 1;
    for (int x = 0; x < ow; ++x)
      for (int co = 0; co < g.out_c; ++co)
        conv_out[at3(y, x, co, ow, g.out_c)] = conv_at(g, in, w, b, y, x, co);
  }
}

void maxpool2x2(int h, int w, int c, const float* in, float* out, Range pooled_rows) {
  const int pw = w / 2;
  for (int py = pooled_rows.begin; py < pooled_rows.end; ++py)
    for (int px = 0; px < pw; ++px)
      for (int ch = 0; ch < c; ++ch) {
        float m = in[at3(2 * py, 2 * px, ch, w, c)];
        m = std::max(m, in[at3(2 * py, 2 * px + 1, ch, w, c)]);
        m = std::max(m, in[at3(2 * py + 1, 2 * px, ch, w, c)]);
        m = std::max(m, in[at3(2 * py + 1, 2 * px + 1, ch, w, c)]);
        out[at3(py, px, ch, pw, c)] = m;
      }
  (void)h;
}

void dense(int in, const float* x, const float* w, const float* b, float* y, Range outs) {
  for (int o = outs.begin; o < outs.end; ++o) {
    double s = 0.0;
    for (int i = 0; i < in; ++i) s += double(w[ptrdiff_t(o) * in + i]) * double(x[i]);
    y[o] = float(double(b[o]) + s);
  }
}

void maxpool2x2_relu_backward(int h, int w, int c, const float* conv_out, const float* d_pooled,
                              float* d_conv, Range pooled_rows) {
  const int ph = h / 2, pw = w / 2;
  for (int py = pooled_rows.begin; py < pooled_rows.end; ++py) {
    for (int y = 2 * py; y < 2 * py + 2; ++y)
      for (int x = 0; x < w; ++x)
        for (int ch = 0; ch < c; ++ch) d_conv[at3(y, x, ch, w, c)] = 0.0f;
    for (int px = 0; px < pw; ++px)
      for (int ch = 0; ch < c; ++ch) {
        int by = 2 * py, bx = 2 * px;  // first maximum in row-major order
        for (int dy = 0; dy < 2; ++dy)
          for (int dx = 0; dx < 2; ++dx)
            if (conv_out[at3(2 * py + dy, 2 * px + dx, ch, w, c)] >
                conv_out[at3(by, bx, ch, w, c)]) {
              by = 2 * py + dy;
              bx = 2 * px + dx;
            }
        if (conv_out[at3(by, bx, ch, w, c)] > 0.0f)
          d_conv[at3(by, bx, ch, w, c)] = d_pooled[at3(py, px, ch, pw, c)];
      }
  }
  if (pooled_rows.end == ph && h % 2 == 1)
    for (int x = 0; x < w; ++x)
      for (int ch = 0; ch < c; ++ch) d_conv[at3(h - 1, x, ch, w, c)] = 0.0f;
}

void conv3x3_backward_weights(const ConvGeom& g, const float* in, const float* d_out, float* dw,
                              float* db, Range out_rows) {
  const int ow = g.out_w();
  for (int ky = 0; ky < 3; ++ky)
    for (int kx = 0; kx < 3; ++kx)
      for (int ci = 0; ci < g.in_c; ++ci)
        for (int co = 0; co < g.out_c; ++co) {
          double s = 0.0;
          for (int y = out_rows.begin; y < out_rows.end; ++y)
            for (int x = 0; x < ow; ++x)
              s += double(in[at3(y + ky, x + kx, ci, g.in_w, g.in_c)]) *
                   double(d_out[at3(y, x, co, ow, g.out_c)]);
          dw[wat(ky, kx, ci, co, g.in_c, g.out_c)] = float(s);
        }
  for (int co = 0; co < g.out_c; ++co) {
    double s = 0.0;
    for (int y = out_rows.begin; y < out_rows.end; ++y)
      for (int x = 0; x < ow; ++x) s += double(d_out[at3(y, x, co, ow, g.out_c)]);
    db[co] = float(s);
  }
}

void conv3x3_backward_data(const ConvGeom& g, const float* d_out, const float* w, float* d_in,
                           Range in_rows) {
  const int oh = g.out_h(), ow = g.out_w();
  for (int y = in_rows.begin; y < in_rows.end; ++y)
    for (int x = 0; x < g.in_w; ++x)
      for (int ci = 0; ci < g.in_c; ++ci) {
        double s = 0.0;
        for (int ky = 0; ky < 3; ++ky)
          for (int kx = 0; kx < 3; ++kx) {
            const int oy = y - ky, ox = x - kx;
            if (oy < 0 || oy >= oh || ox < 0 || ox >= ow) continue;
            for (int co = 0; co < g.out_c; ++co)
              s += double(d_out[at3(oy, ox, co, ow, g.out_c)]) *
                   double(w[wat(ky, kx, ci, co, g.in_c, g.out_c)]);
          }
        d_in[at3(y, x, ci, g.in_w, g.in_c)] = float(s);
      }
}

void dense_backward_sgd(int in, int out, const float* x, const float* dy, float* w, float* v,
                        float* dx, float lr, float mu, float* absmax, Range cols) {
  if (dx != nullptr)
    for (int i = cols.begin; i < cols.end; ++i) {
      double s = 0.0;
      for (int o = 0; o < out; ++o) s += double(w[ptrdiff_t(o) * in + i]) * double(dy[o]);
      dx[i] = float(s);
    }
  for (int o = 0; o < out; ++o)
    for (int i = cols.begin; i < cols.end; ++i) {
      const ptrdiff_t k = ptrdiff_t(o) * in + i;
      const float g = dy[o] * x[i];
      v[k] = mu * v[k] - lr * g;
      w[k] = w[k] + mu * v[k] - lr * g;
      if (absmax != nullptr) absmax[o] = std::max(absmax[o], std::fabs(w[k]));
    }
}

void sgd_nesterov(const float* g, float* w, float* v, float lr, float mu, Range range) {
  for (int i = range.begin; i < range.end; ++i) {
    v[i] = mu * v[i] - lr * g[i];
    w[i] = w[i] + mu * v[i] - lr * g[i];
  }
}

float max_value(const float* v, Range range) {
  float m = -std::numeric_limits<float>::infinity();
  for (int i = range.begin; i < range.end; ++i) m = std::max(m, v[i]);
  return m;
}

float max_abs(const float* v, Range range) {
  float m = 0.0f;
  for (int i = range.begin; i < range.end; ++i) m = std::max(m, std::fabs(v[i]));
  return m;
}

constexpr FloatKernels kReference{"reference",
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

}  // namespace

const FloatKernels& float_kernels_reference() {
  return kReference;
}

}  // namespace bcnav::fw::nn
