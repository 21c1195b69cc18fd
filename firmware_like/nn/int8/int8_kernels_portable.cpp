// The portable int8 kernels (any processor): plain loops over the VNNI weight layout, written
// for the compiler to vectorise (the lane loops have run-time trip counts). The x86 kernels
// share one template instead (int8_kernels_impl.inl), whose fully unrolled register blocks a
// plain-C++ vector type would turn into scalar code here. Same bits as every other table.
#include <cmath>
#include <cstring>

#include "firmware_like/nn/int8/int8_kernels.hpp"
#include "firmware_like/nn/int8/quantize.hpp"

namespace bcnav::fw::nn::int8k {
namespace {

std::int8_t requant_one(std::int32_t acc, const Requant& rq, int c) {
  std::int32_t v = saturating_left_shift(acc, rq.lshift[c]);
  v = saturating_rounding_doubling_high_mul(v, rq.mult[c]);
  v = rounding_divide_by_pot(v, rq.rshift[c]);
  v = v < rq.lo ? rq.lo : v;
  v = v > rq.hi ? rq.hi : v;
  return static_cast<std::int8_t>(v + rq.zero_point);
}

constexpr int kMaxOut = 1024;  // channels per conv (a stack buffer of accumulators)

void conv3x3_pool(const ConvPool& a, int row_begin, int row_end) {
  const int row_stride = a.in_w * a.in_c;
  const int nv = a.out_c / 16;
  const int ksteps = 3 * a.groups;
  std::int32_t acc[4][kMaxOut];
  for (int py = row_begin; py < row_end; ++py) {
    for (int px = 0; px < a.pooled_w; ++px) {
      for (int p = 0; p < 4; ++p) {
        const int y = 2 * py + (p >> 1);
        const int x = 2 * px + (p & 1);
        const std::uint8_t* base = a.in + std::size_t(y) * row_stride + std::size_t(x) * a.in_c;
        std::uint32_t* out = reinterpret_cast<std::uint32_t*>(acc[p]);
        for (int c = 0; c < a.out_c; ++c) out[c] = static_cast<std::uint32_t>(a.bias[c]);
        for (int s = 0; s < ksteps; ++s) {
          const int ky = s / a.groups;
          const int g = s % a.groups;
          const std::uint8_t* in = base + std::size_t(ky) * row_stride + 4 * g;
          const std::int8_t* w = a.w_vnni + std::size_t(s) * a.out_c * 4;
          for (int v = 0; v < nv; ++v) {
            for (int l = 0; l < 16; ++l) {
              const std::int8_t* wl = w + (v * 16 + l) * 4;
              const std::int32_t dot =
                  in[0] * wl[0] + in[1] * wl[1] + in[2] * wl[2] + in[3] * wl[3];
              out[v * 16 + l] += static_cast<std::uint32_t>(dot);
            }
          }
        }
      }
      const std::size_t o = (std::size_t(py) * a.pooled_w + px) * a.out_c;
      for (int c = 0; c < a.out_c; ++c) {
        std::int32_t m = acc[0][c];
        for (int p = 1; p < 4; ++p) m = acc[p][c] > m ? acc[p][c] : m;
        const std::int8_t q = requant_one(m, a.rq, c);
        a.out_q[o + c] = q;
        a.out_u[o + c] = static_cast<std::uint8_t>(q + 128);
      }
    }
  }
}

void dense_u8s8(int k_pad, const std::uint8_t* x, const std::int8_t* w, const std::int32_t* bias,
                std::int32_t* acc, int row_begin, int row_end) {
  for (int o = row_begin; o < row_end; ++o) {
    const std::int8_t* row = w + std::size_t(o) * k_pad;
    std::uint32_t lanes[16] = {};
    for (int i = 0; i < k_pad; i += 16) {
      for (int l = 0; l < 16; ++l) {
        lanes[l] += static_cast<std::uint32_t>(std::int32_t(x[i + l]) * std::int32_t(row[i + l]));
      }
    }
    std::uint32_t sum = static_cast<std::uint32_t>(bias[o]);
    for (int l = 0; l < 16; ++l) sum += lanes[l];
    acc[o] = static_cast<std::int32_t>(sum);
  }
}

void requantize(const std::int32_t* acc, int n, int channels, const Requant& rq, std::int8_t* out) {
  for (int i = 0; i < n; ++i) out[i] = requant_one(acc[i], rq, i % channels);
}

void quantize_rows(int k, int k_pad, const float* w, const float* inv_scale, std::int8_t* q,
                   std::int32_t* row_sum, int row_begin, int row_end) {
  for (int o = row_begin; o < row_end; ++o) {
    const float* src = w + std::size_t(o) * k;
    std::int8_t* dst = q + std::size_t(o) * k_pad;
    const float inv = inv_scale[o];
    std::int32_t sum = 0;
    for (int i = 0; i < k; ++i) {
      const std::int8_t v = quantize_weight(src[i], inv);
      dst[i] = v;
      sum += v;
    }
    for (int i = k; i < k_pad; ++i) dst[i] = 0;
    row_sum[o] = sum;
  }
}

}  // namespace

const Int8Kernels& int8_kernels_portable() {
  static const Int8Kernels k{"portable", conv3x3_pool, dense_u8s8, requantize, quantize_rows};
  return k;
}

}  // namespace bcnav::fw::nn::int8k
