// The int8 forward pass as plain loops over TensorFlow Lite's integer definition (conv ->
// requantize -> pool, dense on q - zero point, int64 sums wrapped to int32): the definition of
// correctness the fast kernels (int8_kernels_impl.inl, every ISA) are tested against bit for
// bit, as kernels/reference.cpp is for the float kernels. Slow on purpose; nothing here is
// vectorised by hand.
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>

#include "firmware_like/nn/int8/int8_network.hpp"
#include "firmware_like/nn/int8/int8_requant_arrays.hpp"
#include "firmware_like/nn/int8/quantize.hpp"

namespace bcnav::fw::nn {
namespace {

// A 3x3 valid conv (stride 1) on int8 values q - z_in, requantized with the ReLU fused (the clamp
// at the output zero point). in_q(i): the int8 value of input element i (HWC, h x w x ci_n);
// out_q: (h - 2) x (w - 2) x co_n.
template <class Input>
void conv3x3_requantize(const Input& in_q, std::int32_t z_in, int h, int w, int ci_n, int co_n,
                        const std::int8_t* wq, const std::int32_t* bias, const RqArrays& rq,
                        TensorQuant q_out, std::int8_t* out_q) {
  for (int y = 0; y < h - 2; ++y) {
    for (int x = 0; x < w - 2; ++x) {
      for (int co = 0; co < co_n; ++co) {
        std::int64_t acc = bias[co];
        for (int ky = 0; ky < 3; ++ky) {
          for (int kx = 0; kx < 3; ++kx) {
            for (int ci = 0; ci < ci_n; ++ci) {
              const std::int32_t v = in_q(std::size_t((y + ky) * w + (x + kx)) * ci_n + ci) - z_in;
              acc += std::int64_t(v) * wq[((std::size_t(ky) * 3 + kx) * ci_n + ci) * co_n + co];
            }
          }
        }
        out_q[(std::size_t(y) * (w - 2) + x) * co_n + co] =
            requantize(wrap_to_int32(acc), rq.get(co), q_out.zero_point, q_out.zero_point, 127);
      }
    }
  }
}

// 2x2 max pooling (floor) of an h x w x c int8 tensor.
void maxpool2x2(const std::int8_t* in, int h, int w, int c, std::int8_t* out) {
  for (int py = 0; py < h / 2; ++py) {
    for (int px = 0; px < w / 2; ++px) {
      for (int ch = 0; ch < c; ++ch) {
        std::int8_t m = -128;
        for (int dy = 0; dy < 2; ++dy) {
          for (int dx = 0; dx < 2; ++dx) {
            const std::int8_t v = in[(std::size_t(2 * py + dy) * w + 2 * px + dx) * c + ch];
            m = v > m ? v : m;
          }
        }
        out[(std::size_t(py) * (w / 2) + px) * c + ch] = m;
      }
    }
  }
}

// acc[o] = bias[o] + sum_i (x[i] - z_x) * w[o * row_stride + i], wrapped to int32.
void dense(const std::int8_t* x, std::size_t n, std::int32_t z_x, const std::int8_t* w,
           std::size_t row_stride, const std::int32_t* bias, int outs, std::int32_t* acc) {
  for (int o = 0; o < outs; ++o) {
    std::int64_t s = bias[o];
    const std::int8_t* row = w + std::size_t(o) * row_stride;
    for (std::size_t i = 0; i < n; ++i) s += std::int64_t(std::int32_t(x[i]) - z_x) * row[i];
    acc[o] = wrap_to_int32(s);
  }
}

}  // namespace

void Int8Engine::forward_reference(std::span<const std::uint8_t> rgb, std::span<float> out) {
  if (rgb.size() < a_.input_size() || out.size() < std::size_t(a_.out)) {
    throw std::invalid_argument("Int8Network::forward_reference: sizes");
  }
  const TensorQuant q0 = input_quant();

  // Input: q = pixel - 128 (scale 1/255, zero point -128).
  const std::uint8_t* px = rgb.data();
  conv3x3_requantize([px](std::size_t i) { return std::int32_t(px[i]) - 128; }, q0.zero_point,
                     a_.in_h, a_.in_w, a_.in_c, a_.conv1, at<std::int8_t>(l_.w1_plain),
                     at<std::int32_t>(l_.b1), RqArrays::at(at<std::int32_t>(l_.rq1), a_.conv1), q1_,
                     at<std::int8_t>(l_.c1));
  maxpool2x2(at<std::int8_t>(l_.c1), a_.c1_h(), a_.c1_w(), a_.conv1, at<std::int8_t>(l_.p1q));
  const std::int8_t* p1 = at<std::int8_t>(l_.p1q);
  conv3x3_requantize([p1](std::size_t i) { return std::int32_t(p1[i]); }, q1_.zero_point, a_.p1_h(),
                     a_.p1_w(), a_.conv1, a_.conv2, at<std::int8_t>(l_.w2_plain),
                     at<std::int32_t>(l_.b2), RqArrays::at(at<std::int32_t>(l_.rq2), a_.conv2), q2_,
                     at<std::int8_t>(l_.c2));
  maxpool2x2(at<std::int8_t>(l_.c2), a_.c2_h(), a_.c2_w(), a_.conv2, at<std::int8_t>(l_.p2q));

  // dense1 on (p2 - z), then h (shared with the fast path); dense2 on (h - z_h).
  dense(at<std::int8_t>(l_.p2q), a_.flat(), q2_.zero_point, at<std::int8_t>(l_.w3), l_.k3_pad,
        at<std::int32_t>(l_.b3), a_.dense, at<std::int32_t>(l_.acc3));
  dense_outputs();
  dense(at<std::int8_t>(l_.hq), std::size_t(a_.dense), qh_.zero_point, at<std::int8_t>(l_.w4),
        l_.k4_pad, at<std::int32_t>(l_.b4), a_.out, at<std::int32_t>(l_.logits));
  sigmoid_outputs(out);
}

}  // namespace bcnav::fw::nn
