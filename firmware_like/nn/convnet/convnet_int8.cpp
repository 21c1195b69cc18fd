#include "firmware_like/nn/convnet/convnet_int8.hpp"

#include <algorithm>
#include <cmath>

#include "firmware_like/nn/arena.hpp"
#include "firmware_like/nn/int8/quantize.hpp"

namespace bcnav::fw::nn {

namespace {

std::size_t largest_map(const ConvNetArch& a) {
  std::size_t m = 0;
  for (int l = 0; l < a.layers; ++l)
    m = std::max(m, std::size_t(a.map(l)) * a.map(l) * a.channels[l]);
  return std::max(m, static_cast<std::size_t>(a.head_out()));
}

std::size_t outputs_total(const ConvNetArch& a) {
  std::size_t n = static_cast<std::size_t>(a.head + a.out);
  for (int l = 0; l < a.layers; ++l) n += static_cast<std::size_t>(a.channels[l]);
  return n;
}

std::size_t weights_total(const ConvNetArch& a) {
  std::size_t n = 0;
  for (int l = 0; l < a.layers; ++l) n += 9 * std::size_t(a.in_c(l)) * a.channels[l];
  const std::size_t top_in = a.head > 0 ? static_cast<std::size_t>(a.head) : a.flat();
  if (a.head > 0) n += a.flat() * a.head;
  return n + top_in * a.out;
}

}  // namespace

ConvNetInt8::ConvNetInt8(const ConvNetArch& arch) : a_(arch) {}

std::size_t ConvNetInt8::arena_bytes(const ConvNetArch& a) {
  const std::size_t outs = outputs_total(a);
  std::size_t bytes = Arena::bytes_for<std::int8_t>(weights_total(a));
  bytes += 3 * Arena::bytes_for<std::int32_t>(outs) + Arena::bytes_for<float>(outs);
  bytes += 2 * Arena::bytes_for<std::int8_t>(largest_map(a));
  bytes += Arena::bytes_for<std::int32_t>(a.input_size());
  bytes += Arena::bytes_for<float>(static_cast<std::size_t>(a.out));
  return bytes + 16 * Arena::kAlign;
}

void ConvNetInt8::attach(std::span<std::byte> memory) {
  std::byte* p = memory.data();
  auto take = [&](std::size_t bytes) {
    std::byte* here = p;
    p += (bytes + Arena::kAlign - 1) / Arena::kAlign * Arena::kAlign;
    return here;
  };
  auto layer = [&](Layer& l, std::size_t weights, std::size_t outs) {
    l.w = reinterpret_cast<std::int8_t*>(take(weights));
    l.bias = reinterpret_cast<std::int32_t*>(take(4 * outs));
    l.mult = reinterpret_cast<std::int32_t*>(take(4 * outs));
    l.shift = reinterpret_cast<std::int32_t*>(take(4 * outs));
    l.wscale = reinterpret_cast<float*>(take(4 * outs));
  };
  for (int l = 0; l < a_.layers; ++l) {
    layer(conv_[l], 9 * std::size_t(a_.in_c(l)) * a_.channels[l],
          static_cast<std::size_t>(a_.channels[l]));
  }
  if (a_.head > 0) layer(head_, a_.flat() * a_.head, static_cast<std::size_t>(a_.head));
  layer(out_, (a_.head > 0 ? static_cast<std::size_t>(a_.head) : a_.flat()) * a_.out,
        static_cast<std::size_t>(a_.out));
  buf_[0] = reinterpret_cast<std::int8_t*>(take(largest_map(a_)));
  buf_[1] = reinterpret_cast<std::int8_t*>(take(largest_map(a_)));
  image_ = reinterpret_cast<std::int32_t*>(take(4 * a_.input_size()));
  out_bias_ = reinterpret_cast<float*>(take(4 * static_cast<std::size_t>(a_.out)));
  if (p > memory.data() + memory.size()) throw std::length_error("ConvNetInt8: arena too small");
}

void ConvNetInt8::refresh(const ConvNetLayout& L, const float* w, const float* bn_scale,
                          const float* bn_shift, const std::size_t* bn_at, const float* ranges) {
  // Quantizes a weight matrix [rows][outs] (each column one output), scaled per output by
  // col_scale (the folded normalization, or 1), into l; returns nothing, fills wscale.
  auto quantize = [](Layer& l, const float* src, std::size_t rows, int outs,
                     const float* col_scale) {
    for (int o = 0; o < outs; ++o) {
      float absmax = 0.0f;
      const float cs = col_scale ? col_scale[o] : 1.0f;
      for (std::size_t r = 0; r < rows; ++r)
        absmax = std::max(absmax, std::abs(src[r * outs + o] * cs));
      l.wscale[o] = weight_scale(absmax);
      const float inv = 1.0f / l.wscale[o];
      for (std::size_t r = 0; r < rows; ++r)
        l.w[r * outs + o] = quantize_weight(src[r * outs + o] * cs, inv);
    }
  };
  float scale_in = 1.0f / 127.5f;  // the image as 2p - 255
  for (int l = 0; l < a_.layers; ++l) {
    Layer& q = conv_[l];
    const int C = a_.channels[l];
    const std::size_t rows = 9 * std::size_t(a_.in_c(l));
    quantize(q, w + L.conv_w[l].at, rows, C, bn_scale + bn_at[l]);
    q.zero_in = l == 0 ? 0 : -128;
    q.scale_out = std::max(ranges[l], 1e-6f) / 255.0f;
    for (int c = 0; c < C; ++c) {
      const double acc_scale = double(scale_in) * q.wscale[c];
      q.bias[c] = quantize_bias(bn_shift[bn_at[l] + c], acc_scale);
      const QuantizedMultiplier m = quantize_multiplier(acc_scale / q.scale_out);
      q.mult[c] = m.multiplier;
      q.shift[c] = m.shift;
    }
    scale_in = q.scale_out;
  }
  if (a_.head > 0) {
    head_.zero_in = -128;
    head_.scale_out = std::max(ranges[a_.layers], 1e-6f) / 255.0f;
    quantize(head_, w + L.head_w.at, a_.flat(), a_.head, nullptr);
    for (int o = 0; o < a_.head; ++o) {
      const double acc_scale = double(scale_in) * head_.wscale[o];
      head_.bias[o] = quantize_bias(w[L.head_b.at + o], acc_scale);
      const QuantizedMultiplier m = quantize_multiplier(acc_scale / head_.scale_out);
      head_.mult[o] = m.multiplier;
      head_.shift[o] = m.shift;
    }
    scale_in = head_.scale_out;
  }
  out_.zero_in = -128;
  quantize(out_, w + L.out_w.at, a_.head > 0 ? static_cast<std::size_t>(a_.head) : a_.flat(),
           a_.out, nullptr);
  for (int o = 0; o < a_.out; ++o) out_bias_[o] = w[L.out_b.at + o];
  in_scale_out_ = scale_in;
}

void ConvNetInt8::forward(std::span<const std::uint8_t> rgb, std::span<float> out) const {
  for (std::size_t i = 0; i < a_.input_size(); ++i) image_[i] = 2 * std::int32_t(rgb[i]) - 255;
  int cur = 0;
  for (int l = 0; l < a_.layers; ++l) {
    const Layer& q = conv_[l];
    const int H = l == 0 ? a_.in : a_.map(l - 1), Ci = a_.in_c(l), Co = a_.channels[l];
    const int O = a_.map(l);
    const std::int8_t* in8 = buf_[cur];
    std::int8_t* dst = buf_[1 - cur];
    for (int oy = 0; oy < O; ++oy) {
      for (int ox = 0; ox < O; ++ox) {
        for (int co = 0; co < Co; ++co) {
          std::int32_t acc = q.bias[co];
          for (int ky = 0; ky < 3; ++ky) {
            const int iy = 2 * oy - 1 + ky;
            if (iy < 0 || iy >= H) continue;
            for (int kx = 0; kx < 3; ++kx) {
              const int ix = 2 * ox - 1 + kx;
              if (ix < 0 || ix >= H) continue;
              const std::size_t px = (std::size_t(iy) * H + ix) * Ci;
              const std::int8_t* wk = q.w + (std::size_t(ky) * 3 + kx) * Ci * Co + co;
              for (int ci = 0; ci < Ci; ++ci) {
                const std::int32_t v =
                    l == 0 ? image_[px + ci] : std::int32_t(in8[px + ci]) - q.zero_in;
                acc = wrap_add(acc, v * std::int32_t(wk[std::size_t(ci) * Co]));
              }
            }
          }
          dst[(std::size_t(oy) * O + ox) * Co + co] =
              requantize(acc, {q.mult[co], q.shift[co]}, -128, -128, 127);
        }
      }
    }
    cur = 1 - cur;
  }
  auto dense = [&](const Layer& q, int in_n, int out_n, const std::int8_t* in8, std::int32_t* acc) {
    std::fill(acc, acc + out_n, 0);
    for (int i = 0; i < in_n; ++i) {
      const std::int32_t v = std::int32_t(in8[i]) - q.zero_in;
      if (v == 0) continue;
      const std::int8_t* row = q.w + std::size_t(i) * out_n;
      for (int o = 0; o < out_n; ++o) acc[o] = wrap_add(acc[o], v * std::int32_t(row[o]));
    }
  };
  std::int32_t acc[1024];
  const auto flat = static_cast<int>(a_.flat());
  const std::int8_t* top = buf_[cur];
  int top_n = flat;
  if (a_.head > 0) {
    dense(head_, flat, a_.head, buf_[cur], acc);
    std::int8_t* dst = buf_[1 - cur];
    for (int o = 0; o < a_.head; ++o) {
      dst[o] = requantize(wrap_add(acc[o], head_.bias[o]), {head_.mult[o], head_.shift[o]}, -128,
                          -128, 127);
    }
    top = dst;
    top_n = a_.head;
  }
  dense(out_, top_n, a_.out, top, acc);
  for (int o = 0; o < a_.out; ++o) {
    const float logit = static_cast<float>(acc[o]) * in_scale_out_ * out_.wscale[o] + out_bias_[o];
    out[o] = 1.0f / (1.0f + std::exp(-logit));
  }
}

}  // namespace bcnav::fw::nn
