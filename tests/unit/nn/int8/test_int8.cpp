// The int8 path: the fixed-point requantization against hand-worked values and double
// arithmetic, quantize/dequantize round trips, the vector requantization of every ISA against
// the scalar definition, the fast forward against the reference forward bit for bit (every
// ISA, 1 and 2 threads), int8 against float outputs, and refresh with and without the
// precomputed dense1 absmax.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "firmware_like/nn/int8/int8_kernels.hpp"
#include "firmware_like/nn/int8/int8_network.hpp"
#include "firmware_like/nn/int8/quantize.hpp"
#include "firmware_like/nn/thread_pool.hpp"
#include "tests/unit/nn/int8/int8_test_util.hpp"

namespace bcnav::fw::nn {
namespace {

using test::AlignedBuffer;

// ---------------------------------------------------------------------------------------------
// Scalar arithmetic
// ---------------------------------------------------------------------------------------------

TEST(Int8Quantize, SaturatingRoundingDoublingHighMulHandWorked) {
  EXPECT_EQ(saturating_rounding_doubling_high_mul(1 << 30, 1 << 30), 1 << 29);
  EXPECT_EQ(saturating_rounding_doubling_high_mul(-(1 << 30), 1 << 30), -(1 << 29));
  // gemmlowp's nudge (1 - 2^30 for a negative product, then truncation) rounds ties up:
  // 3 * 0.5 = 1.5 -> 2, -1.5 -> -1; 0.5 -> 1, -0.5 -> 0; -1.75 -> -2.
  EXPECT_EQ(saturating_rounding_doubling_high_mul(3, 1 << 30), 2);
  EXPECT_EQ(saturating_rounding_doubling_high_mul(-3, 1 << 30), -1);
  EXPECT_EQ(saturating_rounding_doubling_high_mul(1, 1 << 30), 1);
  EXPECT_EQ(saturating_rounding_doubling_high_mul(-1, 1 << 30), 0);
  EXPECT_EQ(saturating_rounding_doubling_high_mul(-7, 1 << 30), -3);  // -3.5 -> -3
  EXPECT_EQ(saturating_rounding_doubling_high_mul(-7, 1 << 29), -2);  // -1.75 -> -2
  // 5 * 0.25 = 1.25 -> 1.
  EXPECT_EQ(saturating_rounding_doubling_high_mul(5, 1 << 29), 1);
  EXPECT_EQ(saturating_rounding_doubling_high_mul(kInt32Min, kInt32Min), kInt32Max);
  EXPECT_EQ(saturating_rounding_doubling_high_mul(kInt32Max, kInt32Max), kInt32Max - 1);
}

TEST(Int8Quantize, RoundingDivideByPotHandWorked) {
  EXPECT_EQ(rounding_divide_by_pot(5, 1), 3);    // 2.5 -> 3
  EXPECT_EQ(rounding_divide_by_pot(-5, 1), -3);  // -2.5 -> -3
  EXPECT_EQ(rounding_divide_by_pot(7, 2), 2);    // 1.75
  EXPECT_EQ(rounding_divide_by_pot(6, 2), 2);    // 1.5 -> 2
  EXPECT_EQ(rounding_divide_by_pot(-6, 2), -2);  // -1.5 -> -2
  EXPECT_EQ(rounding_divide_by_pot(-7, 2), -2);  // -1.75
  EXPECT_EQ(rounding_divide_by_pot(-5, 2), -1);  // -1.25
  EXPECT_EQ(rounding_divide_by_pot(123, 0), 123);
  EXPECT_EQ(rounding_divide_by_pot(kInt32Max, 31), 1);
  EXPECT_EQ(rounding_divide_by_pot(kInt32Min, 31), -1);
}

TEST(Int8Quantize, QuantizeMultiplierHandWorked) {
  auto q = quantize_multiplier(0.5);
  EXPECT_EQ(q.multiplier, 1 << 30);
  EXPECT_EQ(q.shift, 0);
  q = quantize_multiplier(0.25);
  EXPECT_EQ(q.multiplier, 1 << 30);
  EXPECT_EQ(q.shift, -1);
  q = quantize_multiplier(0.75);
  EXPECT_EQ(q.multiplier, 3 << 29);
  EXPECT_EQ(q.shift, 0);
  q = quantize_multiplier(1.0);
  EXPECT_EQ(q.multiplier, 1 << 30);
  EXPECT_EQ(q.shift, 1);
  q = quantize_multiplier(3.0);
  EXPECT_EQ(q.multiplier, 3 << 29);
  EXPECT_EQ(q.shift, 2);
  q = quantize_multiplier(0.0);
  EXPECT_EQ(q.multiplier, 0);
  q = quantize_multiplier(1e-12);  // below 2^-32: zero
  EXPECT_EQ(q.multiplier, 0);
  // A fraction that rounds up to 2^31 is renormalised.
  q = quantize_multiplier(std::nextafter(1.0, 0.0));
  EXPECT_EQ(q.multiplier, 1 << 30);
  EXPECT_EQ(q.shift, 1);

  EXPECT_EQ(multiply_by_quantized_multiplier(100, 1 << 30, 0), 50);
  EXPECT_EQ(multiply_by_quantized_multiplier(101, 1 << 30, 0), 51);       // 50.5 -> 51
  EXPECT_EQ(multiply_by_quantized_multiplier(-101, 1 << 30, 0), -50);     // SRDHM: tie up
  EXPECT_EQ(multiply_by_quantized_multiplier(-1001, 1 << 30, -1), -250);  // -250.25
  EXPECT_EQ(multiply_by_quantized_multiplier(-1002, 1 << 30, -1), -251);  // -250.5: RDBPOT away
  EXPECT_EQ(multiply_by_quantized_multiplier(1000, 1 << 30, -1), 250);
  EXPECT_EQ(multiply_by_quantized_multiplier(10, 1 << 30, 1), 10);  // * 1.0
  EXPECT_EQ(multiply_by_quantized_multiplier(10, 3 << 29, 2), 30);  // * 3.0
  // 0.1 * 1234 = 123.4
  const auto m = quantize_multiplier(0.1);
  EXPECT_EQ(multiply_by_quantized_multiplier(1234, m.multiplier, m.shift), 123);
  EXPECT_EQ(multiply_by_quantized_multiplier(-1234, m.multiplier, m.shift), -123);
  // 1235 * 0.1 = 123.5 - 2e-8: SRDHM gives 988 (the multiplier is 0.8 * 2^-3), RDBPOT 988 / 8
  // = 123.5 -> 124: the two roundings of TFLite.
  EXPECT_EQ(multiply_by_quantized_multiplier(1235, m.multiplier, m.shift), 124);
  // The left shift saturates instead of overflowing.
  EXPECT_EQ(multiply_by_quantized_multiplier(kInt32Max, 1 << 30, 3), kInt32Max / 2 + 1);
}

TEST(Int8Quantize, MultiplierAgainstDouble) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> log_m(std::log(1e-7), std::log(0.999));
  std::uniform_int_distribution<std::int32_t> xs(-(1 << 28), 1 << 28);
  double sum_err = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double real = std::exp(log_m(rng));
    const std::int32_t x = xs(rng);
    const auto q = quantize_multiplier(real);
    const std::int32_t got = multiply_by_quantized_multiplier(x, q.multiplier, q.shift);
    // The exact product with the quantized multiplier, then one rounding (ties away).
    const long double mq = std::ldexp(static_cast<long double>(q.multiplier), q.shift - 31);
    const long double exact = static_cast<long double>(x) * mq;
    // Two roundings (SRDHM then the shift) are at most 1 away from one rounding of the exact
    // product; the quantized multiplier itself is within 2^-31 relative of `real`.
    ASSERT_LE(std::fabs(static_cast<long double>(got) - exact), 1.0L) << x << " * " << real;
    ASSERT_LE(std::fabs(static_cast<double>(got) - double(x) * real),
              1.0 + std::fabs(double(x) * real) * 1e-9)
        << x << " * " << real;
    sum_err += std::fabs(double(got) - double(x) * real);
  }
  // Nearly all of them are correctly rounded: the mean error is that of one rounding (1/4).
  EXPECT_LT(sum_err / n, 0.26);
}

TEST(Int8Quantize, ActivationParamsAndRoundTrips) {
  // A ReLU range [0, 2.55]: scale 0.01, zero point -128.
  TensorQuant q = choose_activation_quant(0.f, 2.55f);
  EXPECT_FLOAT_EQ(q.scale, 0.01f);
  EXPECT_EQ(q.zero_point, -128);
  // The input convention: [0, 1] -> 1/255, -128, and pixel p maps to p - 128.
  q = choose_activation_quant(0.f, 1.f);
  EXPECT_FLOAT_EQ(q.scale, 1.f / 255.f);
  EXPECT_EQ(q.zero_point, -128);
  for (int p = 0; p < 256; ++p) EXPECT_EQ(quantize_activation(float(p) / 255.f, q), p - 128);
  // A symmetric range: zero point nudged to an integer, 0.0 exactly representable.
  q = choose_activation_quant(-1.f, 1.f);
  EXPECT_FLOAT_EQ(q.scale, 2.f / 255.f);
  EXPECT_TRUE(q.zero_point == 0 || q.zero_point == -1);
  EXPECT_EQ(dequantize(q.zero_point, q), 0.f);
  // A range not containing 0 is widened to contain it.
  q = choose_activation_quant(0.5f, 2.f);
  EXPECT_EQ(q.zero_point, -128);
  EXPECT_FLOAT_EQ(q.scale, 2.f / 255.f);
  q = choose_activation_quant(-3.f, -1.f);
  EXPECT_EQ(q.zero_point, 127);
  // Empty range: a usable scale.
  q = choose_activation_quant(0.f, 0.f);
  EXPECT_GT(q.scale, 0.f);

  std::mt19937_64 rng(3);
  for (auto [lo, hi] : {std::pair{0.f, 6.f}, std::pair{-2.5f, 7.f}, std::pair{-0.01f, 0.03f}}) {
    q = choose_activation_quant(lo, hi);
    // Every code survives dequantize -> quantize.
    for (int c = -128; c < 128; ++c) {
      EXPECT_EQ(quantize_activation(dequantize(c, q), q), c) << lo << " " << hi;
    }
    // Every real in range is within half a step of its code's value.
    std::uniform_real_distribution<float> u(lo, hi);
    for (int i = 0; i < 10000; ++i) {
      const float x = u(rng);
      EXPECT_LE(std::fabs(dequantize(quantize_activation(x, q), q) - x), 0.5f * q.scale * 1.001f);
    }
    // Out of range values clamp.
    EXPECT_EQ(quantize_activation(hi + 100.f, q), 127);
    EXPECT_EQ(quantize_activation(lo - 100.f, q), -128);
  }
}

TEST(Int8Quantize, WeightRoundTrips) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<float> u(-0.3f, 0.3f);
  std::vector<float> w(1000);
  for (auto& v : w) v = u(rng);
  float absmax = 0.f;
  for (float v : w) absmax = std::max(absmax, std::fabs(v));
  const float s = weight_scale(absmax);
  EXPECT_FLOAT_EQ(s, absmax / 127.f);
  for (float v : w) {
    const std::int8_t q = quantize_weight(v, 1.f / s);
    EXPECT_GE(q, -127);
    EXPECT_LE(std::fabs(float(q) * s - v), 0.5f * s * 1.0001f);
  }
  EXPECT_EQ(quantize_weight(absmax, 1.f / s), 127);
  EXPECT_EQ(quantize_weight(-absmax, 1.f / s), -127);
  EXPECT_EQ(quantize_weight(2.5f, 1.f), 3);  // ties away from zero, like std::round
  EXPECT_EQ(quantize_weight(-2.5f, 1.f), -3);
  EXPECT_EQ(quantize_weight(1000.f, 1.f), 127);  // clamped
  EXPECT_EQ(quantize_weight(std::nanf(""), 1.f), -127);
  EXPECT_EQ(weight_scale(0.f), 1.f);
  EXPECT_EQ(quantize_bias(1e30f, 1.0), kInt32Max);
  EXPECT_EQ(quantize_bias(-1e30f, 1.0), kInt32Min);
  EXPECT_EQ(quantize_bias(2.5f, 0.5), 5);
}

// ---------------------------------------------------------------------------------------------
// Kernels of every ISA against the scalar definition
// ---------------------------------------------------------------------------------------------

TEST(Int8Kernels, RequantizeMatchesScalarOnEveryIsa) {
  constexpr int kChannels = 48;
  std::mt19937_64 rng(11);
  std::vector<std::int32_t> mult(kChannels), ls(kChannels), rs(kChannels), mask(kChannels),
      half(kChannels);
  std::vector<QuantizedMultiplier> qm(kChannels);
  std::uniform_real_distribution<double> log_m(std::log(1e-9), std::log(40.0));
  for (int c = 0; c < kChannels; ++c) {
    qm[c] = quantize_multiplier(c == 0 ? 1.0 : (c == 1 ? 0.0 : std::exp(log_m(rng))));
    if (c == 2) qm[c] = {kInt32Max, 30};  // the largest left shift
    if (c == 3) qm[c] = {1 << 30, -31};   // the largest right shift
    mult[c] = qm[c].multiplier;
    ls[c] = qm[c].shift > 0 ? qm[c].shift : 0;
    rs[c] = qm[c].shift > 0 ? 0 : -qm[c].shift;
    mask[c] = static_cast<std::int32_t>((std::int64_t(1) << rs[c]) - 1);
    half[c] = mask[c] >> 1;
  }
  const int n = kChannels * 400;
  std::vector<std::int32_t> acc(n);
  const std::int32_t specials[] = {
      0,       1,          -1,    kInt32Max, kInt32Min, kInt32Max - 1, kInt32Min + 1,
      1 << 30, -(1 << 30), 12345, -12345};
  for (int i = 0; i < n; ++i) {
    const int kind = i % 4;
    if (i < kChannels * 11) {
      acc[i] = specials[i / kChannels];
    } else if (kind == 0) {
      acc[i] = static_cast<std::int32_t>(rng());
    } else {
      std::uniform_int_distribution<std::int32_t> small(-(1 << (6 * kind)), 1 << (6 * kind));
      acc[i] = small(rng);
    }
  }
  for (int zp : {-128, 0, 17}) {
    for (bool relu : {true, false}) {
      int8k::Requant rq;
      rq.mult = mult.data();
      rq.lshift = ls.data();
      rq.rshift = rs.data();
      rq.mask = mask.data();
      rq.half = half.data();
      rq.zero_point = zp;
      rq.lo = (relu ? zp : -128) - zp;
      rq.hi = 127 - zp;
      std::vector<std::int8_t> want(n);
      for (int i = 0; i < n; ++i) {
        want[i] = requantize(acc[i], qm[i % kChannels], zp, relu ? zp : -128, 127);
      }
      for (Isa isa : test::supported_isas()) {
        const auto& k = int8k::int8_kernels(isa);
        std::vector<std::int8_t> got(n);
        k.requantize(acc.data(), n, kChannels, rq, got.data());
        for (int i = 0; i < n; ++i) {
          ASSERT_EQ(got[i], want[i])
              << k.name << " acc " << acc[i] << " channel " << i % kChannels << " zp " << zp;
        }
      }
    }
  }
}

// conv3x3_pool of every ISA against the scalar definition (conv, pool of the int32
// accumulators, requantize), on RGB (the conv1 kernel that regroups K into 7 groups) and
// 32-channel inputs, odd widths (block tails), left shifts and accumulators that wrap.
TEST(Int8Kernels, ConvPoolMatchesScalarOnEveryIsa) {
  std::mt19937_64 rng(5);
  for (int in_c : {3, 32}) {
    for (bool lshift : {false, true}) {
      constexpr int kOut = 32, kH = 13, kW = 23;
      const int groups = (3 * in_c + 3) / 4, row = 3 * in_c;
      const int ph = (kH - 2) / 2, pw = (kW - 2) / 2;
      std::vector<std::uint8_t> in(std::size_t(kH) * kW * in_c + 64, 0);
      for (std::size_t i = 0; i < std::size_t(kH) * kW * in_c; ++i) {
        in[i] = static_cast<std::uint8_t>(rng());
      }
      std::vector<std::int8_t> plain(std::size_t(9) * in_c * kOut);
      for (auto& v : plain) v = static_cast<std::int8_t>(int(rng() % 255) - 127);
      std::vector<std::int8_t> vnni(std::size_t(3) * groups * kOut * 4);
      std::vector<std::int16_t> avx2(std::size_t(3) * groups * kOut * 8);
      for (int ky = 0; ky < 3; ++ky) {
        for (int g = 0; g < groups; ++g) {
          for (int co = 0; co < kOut; ++co) {
            for (int e = 0; e < 4; ++e) {
              const int kk = 4 * g + e;
              const std::int8_t v =
                  kk < row ? plain[(std::size_t(ky) * row + kk) * kOut + co] : std::int8_t{0};
              const std::size_t sg = std::size_t(ky) * groups + g;
              vnni[(sg * kOut + co) * 4 + e] = v;
              avx2[((sg * (kOut / 8) + co / 8) * 2 + (e & 1)) * 16 + (co % 8) * 2 + (e >> 1)] = v;
            }
          }
        }
      }
      std::vector<std::int32_t> bias(kOut), mult(kOut), ls(kOut), rs(kOut), mask(kOut), half(kOut);
      std::vector<QuantizedMultiplier> qm(kOut);
      std::uniform_real_distribution<double> log_m(std::log(1e-7), std::log(lshift ? 50.0 : 0.9));
      for (int co = 0; co < kOut; ++co) {
        qm[co] = quantize_multiplier(std::exp(log_m(rng)));
        // A few huge biases: accumulators beyond the int32 range wrap (mod 2^32) on every path.
        bias[co] = co % 7 == 3 ? kInt32Max - 1000 * co
                               : static_cast<std::int32_t>(rng() % 200001) - 100000;
        mult[co] = qm[co].multiplier;
        ls[co] = qm[co].shift > 0 ? qm[co].shift : 0;
        rs[co] = qm[co].shift > 0 ? 0 : -qm[co].shift;
        mask[co] = static_cast<std::int32_t>((std::int64_t(1) << rs[co]) - 1);
        half[co] = mask[co] >> 1;
      }
      for (int zp : {-128, -5, 60}) {
        for (bool relu : {true, false}) {
          int8k::ConvPool a;
          a.in = in.data();
          a.in_w = kW;
          a.in_c = in_c;
          a.groups = groups;
          a.out_c = kOut;
          a.pooled_w = pw;
          a.w_vnni = vnni.data();
          a.w_avx2 = avx2.data();
          a.bias = bias.data();
          a.rq.mult = mult.data();
          a.rq.lshift = ls.data();
          a.rq.rshift = rs.data();
          a.rq.mask = mask.data();
          a.rq.half = half.data();
          a.rq.zero_point = zp;
          a.rq.lo = (relu ? zp : -128) - zp;
          a.rq.hi = 127 - zp;
          const std::size_t n = std::size_t(ph) * pw * kOut;
          std::vector<std::int8_t> want(n);
          for (int py = 0; py < ph; ++py) {
            for (int px = 0; px < pw; ++px) {
              for (int co = 0; co < kOut; ++co) {
                std::int32_t m = kInt32Min;
                for (int d = 0; d < 4; ++d) {
                  const int y = 2 * py + d / 2, x = 2 * px + d % 2;
                  std::int32_t acc = bias[co];
                  for (int ky = 0; ky < 3; ++ky) {
                    for (int kk = 0; kk < row; ++kk) {
                      const std::int32_t u = in[(std::size_t(y + ky) * kW + x) * in_c + kk];
                      acc = wrap_add(acc, u * plain[(std::size_t(ky) * row + kk) * kOut + co]);
                    }
                  }
                  m = acc > m ? acc : m;
                }
                want[(std::size_t(py) * pw + px) * kOut + co] =
                    requantize(m, qm[co], zp, relu ? zp : -128, 127);
              }
            }
          }
          for (Isa isa : test::supported_isas()) {
            const auto& k = int8k::int8_kernels(isa);
            std::vector<std::int8_t> got_q(n, 0);
            std::vector<std::uint8_t> got_u(n, 0);
            a.out_q = got_q.data();
            a.out_u = got_u.data();
            k.conv3x3_pool(a, 0, ph / 2);  // in two calls, as split over threads
            k.conv3x3_pool(a, ph / 2, ph);
            for (std::size_t i = 0; i < n; ++i) {
              ASSERT_EQ(got_q[i], want[i])
                  << k.name << " in_c " << in_c << " zp " << zp << " relu " << relu << " at " << i;
              ASSERT_EQ(got_u[i], std::uint8_t(want[i] + 128)) << k.name << " at " << i;
            }
          }
        }
      }
    }
  }
}

TEST(Int8Kernels, QuantizeRowsMatchOnEveryIsa) {
  std::mt19937_64 rng(13);
  for (int k : {1, 7, 15, 16, 17, 63, 64, 100, 1000}) {
    const int rows = 5;
    const int k_pad = (k + 63) / 64 * 64;
    std::vector<float> w(std::size_t(rows) * k);
    std::normal_distribution<float> g(0.f, 0.1f);
    for (auto& v : w) v = g(rng);
    // Exact ties and clamping.
    w[0] = 0.5f / 8.f;
    if (k > 3) w[3] = -2.5f / 8.f;
    std::vector<float> inv(rows, 8.f);
    inv[1] = 1e6f;  // everything clamps
    std::vector<std::int8_t> want(std::size_t(rows) * k_pad, 99);
    std::vector<std::int32_t> want_sum(rows);
    int8k::int8_kernels_portable().quantize_rows(k, k_pad, w.data(), inv.data(), want.data(),
                                                 want_sum.data(), 0, rows);
    EXPECT_EQ(want[0], 1);  // 0.5 -> 1
    for (int o = 0; o < rows; ++o) {
      for (int i = 0; i < k; ++i) {
        ASSERT_EQ(want[std::size_t(o) * k_pad + i],
                  quantize_weight(w[std::size_t(o) * k + i], inv[o]));
      }
      for (int i = k; i < k_pad; ++i) ASSERT_EQ(want[std::size_t(o) * k_pad + i], 0);
    }
    for (Isa isa : test::supported_isas()) {
      const auto& kt = int8k::int8_kernels(isa);
      std::vector<std::int8_t> got(std::size_t(rows) * k_pad, 99);
      std::vector<std::int32_t> got_sum(rows);
      kt.quantize_rows(k, k_pad, w.data(), inv.data(), got.data(), got_sum.data(), 0, rows);
      EXPECT_EQ(got, want) << kt.name << " k " << k;
      EXPECT_EQ(got_sum, want_sum) << kt.name << " k " << k;
    }
  }
}

TEST(Int8Kernels, DenseMatchesScalarIncludingWraparound) {
  std::mt19937_64 rng(17);
  const int k_pad = 64 * 40, rows = 11;
  std::vector<std::uint8_t> x(k_pad);
  std::vector<std::int8_t> w(std::size_t(rows) * k_pad);
  std::vector<std::int32_t> bias(rows);
  for (auto& v : x) v = static_cast<std::uint8_t>(rng());
  for (auto& v : w) v = static_cast<std::int8_t>(rng());
  for (auto& v : bias) v = static_cast<std::int32_t>(rng());
  // Row 0 is the worst case: 255 * -128 everywhere plus INT32_MIN bias (wraps).
  for (auto& v : x) v = v | 0x80;
  for (int i = 0; i < k_pad; ++i) w[i] = -128;
  bias[0] = kInt32Min;
  std::vector<std::int32_t> want(rows);
  for (int o = 0; o < rows; ++o) {
    std::int64_t s = bias[o];
    for (int i = 0; i < k_pad; ++i) s += std::int64_t(x[i]) * w[std::size_t(o) * k_pad + i];
    want[o] = wrap_to_int32(s);
  }
  for (Isa isa : test::supported_isas()) {
    const auto& kt = int8k::int8_kernels(isa);
    std::vector<std::int32_t> got(rows);
    kt.dense_u8s8(k_pad, x.data(), w.data(), bias.data(), got.data(), 0, 5);
    kt.dense_u8s8(k_pad, x.data(), w.data(), bias.data(), got.data(), 5, rows);
    EXPECT_EQ(got, want) << kt.name;
  }
}

// ---------------------------------------------------------------------------------------------
// The network
// ---------------------------------------------------------------------------------------------

struct Snapshot {
  std::vector<std::int8_t> p1, p2, h;
  std::vector<std::int32_t> logits;
  std::vector<float> out;
  bool operator==(const Snapshot&) const = default;
};

template <Arch A>
Snapshot snap(const Int8Network<A>& n, const std::vector<float>& out) {
  return {{n.p1().begin(), n.p1().end()},
          {n.p2().begin(), n.p2().end()},
          {n.h().begin(), n.h().end()},
          {n.logits().begin(), n.logits().end()},
          out};
}

template <Arch A>
ActivationRanges calibrate(const std::vector<float>& params, int images, std::uint64_t seed) {
  ActivationRanges r;
  for (int i = 0; i < images; ++i) {
    test::float_forward(A, params, test::random_image(A, seed + std::uint64_t(i)), &r);
  }
  return r;
}

// Fast against reference (every ISA, 1 and 2 threads), ISAs against each other, refresh with
// and without absmax. Returns the max |int8 - float| over the test images.
template <Arch A>
void check_network(std::uint64_t seed, int images, double max_diff_bound, double mean_diff_bound) {
  const std::vector<float> params = test::random_params(A, seed);
  const ActivationRanges ranges = calibrate<A>(params, 4, seed * 100);
  const std::vector<float> absmax = test::dense1_absmax(A, params);
  ThreadPool pool1(1), pool2(2);
  std::vector<Snapshot> first_isa;  // per image, from the first ISA
  double max_diff = 0.0, sum_diff = 0.0;
  int count = 0;
  for (Isa isa : test::supported_isas()) {
    AlignedBuffer arena(Int8Network<A>::kArenaBytes);
    Int8Network<A> net(arena.span(), isa);
    ASSERT_EQ(net.isa(), isa);
    net.refresh(params, ranges, nullptr, pool2);
    // Refresh with the absmax given: identical weights and outputs.
    AlignedBuffer arena2(Int8Network<A>::kArenaBytes);
    Int8Network<A> net2(arena2.span(), isa);
    net2.refresh(params, ranges, absmax.data(), pool1);
    for (int o = 0; o < A.dense; ++o) {
      ASSERT_TRUE(std::ranges::equal(net.dense1_row(o), net2.dense1_row(o))) << o;
      ASSERT_EQ(net.dense1_scale(o), net2.dense1_scale(o));
    }
    for (int i = 0; i < images; ++i) {
      const auto img = i % 3 == 2 ? test::noise_image(A, seed + 7 * std::uint64_t(i))
                                  : test::random_image(A, seed * 100 + std::uint64_t(i));
      std::vector<float> out(std::size_t(A.out));
      net.forward_reference(img, out);
      const Snapshot ref = snap(net, out);
      std::fill(out.begin(), out.end(), -1.f);
      net.forward(img, out, pool1);
      const Snapshot fast1 = snap(net, out);
      net.forward(img, out, pool2);
      const Snapshot fast2 = snap(net, out);
      net2.forward(img, out, pool2);
      const Snapshot other = snap(net2, out);
      ASSERT_TRUE(ref.p1 == fast1.p1) << net.kernels_name() << " image " << i;
      ASSERT_TRUE(ref.p2 == fast1.p2) << net.kernels_name() << " image " << i;
      ASSERT_TRUE(ref.h == fast1.h) << net.kernels_name() << " image " << i;
      ASSERT_EQ(ref.logits, fast1.logits) << net.kernels_name() << " image " << i;
      ASSERT_EQ(ref.out, fast1.out) << net.kernels_name() << " image " << i;
      ASSERT_TRUE(fast1 == fast2) << net.kernels_name() << " threads";
      ASSERT_TRUE(fast1 == other) << net.kernels_name() << " absmax given";
      if (first_isa.size() < std::size_t(images)) {
        first_isa.push_back(ref);
        const auto fl = test::float_forward(A, params, img);
        for (int o = 0; o < A.out; ++o) {
          const double d = std::fabs(double(ref.out[o]) - double(fl[o]));
          max_diff = std::max(max_diff, d);
          sum_diff += d;
          ++count;
        }
      } else {
        ASSERT_TRUE(first_isa[std::size_t(i)] == ref) << net.kernels_name() << " vs first ISA";
      }
    }
  }
  const double mean_diff = sum_diff / count;
  std::printf("  |int8 - float| sigmoid outputs: max %.5f mean %.5f over %d\n", max_diff, mean_diff,
              count);
  EXPECT_LE(max_diff, max_diff_bound);
  EXPECT_LE(mean_diff, mean_diff_bound);
}

constexpr Arch kSmall{20, 18, 3, 32, 32, 16, true, 0.0f, 8};
// conv2 64 filters, dense1 without activation (authors' variant); odd conv sizes (floor pool).
constexpr Arch kSmallAuthors{21, 19, 3, 32, 64, 16, false, 0.0f, 12};
// Wider dense, more conv filters than one AVX-512 chunk of 4 vectors.
constexpr Arch kSmallWide{26, 30, 3, 48, 80, 37, true, 0.0f, 5};

TEST(Int8Network, SmallFastMatchesReferenceAndFloat) {
  check_network<kSmall>(1, 9, 0.03, 0.01);
}
TEST(Int8Network, SmallAuthorsFastMatchesReferenceAndFloat) {
  check_network<kSmallAuthors>(2, 9, 0.03, 0.01);
}
TEST(Int8Network, SmallWideFastMatchesReferenceAndFloat) {
  check_network<kSmallWide>(3, 6, 0.03, 0.01);
}

TEST(Int8Network, ForwardDoesNotDependOnStaleState) {
  // Two networks, one having run other images before: same results.
  const auto params = test::random_params(kSmall, 9);
  const auto ranges = calibrate<kSmall>(params, 2, 900);
  ThreadPool pool(1);
  AlignedBuffer a1(Int8Network<kSmall>::kArenaBytes), a2(Int8Network<kSmall>::kArenaBytes);
  Int8Network<kSmall> n1(a1.span(), best_isa()), n2(a2.span(), best_isa());
  n1.refresh(params, ranges, nullptr, pool);
  n2.refresh(params, ranges, nullptr, pool);
  std::vector<float> o1(kSmall.out), o2(kSmall.out);
  for (int i = 0; i < 3; ++i)
    n2.forward(test::noise_image(kSmall, 50 + std::uint64_t(i)), o2, pool);
  const auto img = test::random_image(kSmall, 77);
  n1.forward(img, o1, pool);
  n2.forward(img, o2, pool);
  EXPECT_EQ(o1, o2);
  // A refresh with new weights changes the outputs, and refreshing back restores them.
  auto params2 = params;
  for (auto& v : params2) v *= 0.9f;
  n2.refresh(params2, ranges, nullptr, pool);
  n2.forward(img, o2, pool);
  EXPECT_NE(o1, o2);
  n2.refresh(params, ranges, nullptr, pool);
  n2.forward(img, o2, pool);
  EXPECT_EQ(o1, o2);
}

TEST(Int8Network, ArenaChecks) {
  AlignedBuffer a(Int8Network<kSmall>::kArenaBytes + 64);
  EXPECT_THROW(Int8Network<kSmall>(a.span().subspan(0, Int8Network<kSmall>::kArenaBytes - 1),
                                   Isa::kPortable),
               std::invalid_argument);
  EXPECT_THROW(
      Int8Network<kSmall>(a.span().subspan(1, Int8Network<kSmall>::kArenaBytes), Isa::kPortable),
      std::invalid_argument);
}

// The paper's network once: bit-exact on every ISA, close to float; prints timings.
TEST(Int8Network, PaperArch) {
  constexpr Arch A = paper_arch(8);
  const std::vector<float> params = test::random_params(A, 21);
  ActivationRanges ranges;
  std::vector<std::vector<std::uint8_t>> imgs;
  for (int i = 0; i < 3; ++i) imgs.push_back(test::random_image(A, 2100 + std::uint64_t(i)));
  std::vector<std::vector<float>> fl;
  for (const auto& img : imgs) fl.push_back(test::float_forward(A, params, img, &ranges));
  const std::vector<float> absmax = test::dense1_absmax(A, params);
  ThreadPool pool1(1), pool2(2);
  AlignedBuffer arena(Int8Network<A>::kArenaBytes);
  std::printf("  arena %.1f MB\n", double(Int8Network<A>::kArenaBytes) / 1e6);
  std::vector<float> want(A.out);
  double max_diff = 0.0, sum_diff = 0.0;
  int count = 0;
  std::vector<std::vector<float>> first;
  for (Isa isa : test::supported_isas()) {
    Int8Network<A> net(arena.span(), isa);
    using clock = std::chrono::steady_clock;
    auto t0 = clock::now();
    net.refresh(params, ranges, nullptr, pool1);
    auto t1 = clock::now();
    net.refresh(params, ranges, absmax.data(), pool1);
    auto t2 = clock::now();
    std::printf("  %s refresh (1 thread): %.2f ms computing absmax, %.2f ms given it\n",
                net.kernels_name(), std::chrono::duration<double, std::milli>(t1 - t0).count(),
                std::chrono::duration<double, std::milli>(t2 - t1).count());
    for (std::size_t i = 0; i < imgs.size(); ++i) {
      std::vector<float> out(A.out);
      net.forward_reference(imgs[i], out);
      const Snapshot ref = snap(net, out);
      net.forward(imgs[i], out, pool1);
      ASSERT_TRUE(snap(net, out) == ref) << net.kernels_name();
      net.forward(imgs[i], out, pool2);
      ASSERT_TRUE(snap(net, out) == ref) << net.kernels_name() << " 2 threads";
      if (first.size() < imgs.size()) {
        first.push_back(out);
        for (int o = 0; o < A.out; ++o) {
          const double d = std::fabs(double(out[o]) - double(fl[i][o]));
          max_diff = std::max(max_diff, d);
          sum_diff += d;
          ++count;
        }
      } else {
        ASSERT_EQ(first[i], out) << net.kernels_name() << " vs first ISA";
      }
    }
    std::vector<float> out(A.out);
    double best = 1e30;
    for (int r = 0; r < 10; ++r) {
      auto s = clock::now();
      net.forward(imgs[0], out, pool1);
      best = std::min(best, std::chrono::duration<double, std::milli>(clock::now() - s).count());
    }
    std::printf("  %s forward (1 thread): best of 10 %.3f ms\n", net.kernels_name(), best);
  }
  std::printf("  |int8 - float| sigmoid outputs: max %.5f mean %.5f over %d\n", max_diff,
              sum_diff / count, count);
  EXPECT_LE(max_diff, 0.03);
  EXPECT_LE(sum_diff / count, 0.01);
}

}  // namespace
}  // namespace bcnav::fw::nn
