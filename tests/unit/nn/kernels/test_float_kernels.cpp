// Every fast float kernel table this CPU supports against the reference kernels, on random data
// at awkward small shapes, within 1e-5 of the sum of |terms| of each output.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "firmware_like/nn/cpu_features.hpp"
#include "firmware_like/nn/kernels/float_kernels.hpp"
#include "tests/unit/nn/kernels/kernel_test_util.hpp"

namespace bcnav::fw::nn::test {
namespace {

class FloatKernelsVsReference : public ::testing::TestWithParam<const FloatKernels*> {
 protected:
  const FloatKernels& k() const { return *GetParam(); }
  const FloatKernels& ref() const { return float_kernels_reference(); }
};

// in_h, in_w, in_c, out_c: odd and even sizes, tails of every tile width, in_c 1/3/5/16/32,
// out_c 16..80 (80 = two 32-channel blocks and a 16-channel one).
const ConvGeom kConvShapes[] = {
    {7, 9, 3, 32},  {8, 11, 32, 32}, {9, 16, 32, 64},  {5, 5, 16, 16},  {6, 21, 3, 48},
    {4, 30, 1, 16}, {3, 3, 5, 32},   {10, 13, 32, 80}, {11, 34, 3, 32}, {4, 4, 32, 64},
};

struct ConvData {
  std::vector<float> in, w, b;
  ConvData(const ConvGeom& g, unsigned seed)
      : in(random_vec(std::size_t(g.in_h) * g.in_w * g.in_c, -1.0f, 1.0f, seed)),
        w(random_vec(std::size_t(9) * g.in_c * g.out_c, -0.5f, 0.5f, seed + 1)),
        b(random_vec(std::size_t(g.out_c), -0.3f, 0.3f, seed + 2)) {}
};

std::size_t conv_out_size(const ConvGeom& g) {
  return std::size_t(g.out_h()) * g.out_w() * g.out_c;
}
std::size_t pooled_size(const ConvGeom& g) {
  return std::size_t(g.pooled_h()) * g.pooled_w() * g.out_c;
}

TEST_P(FloatKernelsVsReference, Conv3x3Relu) {
  unsigned seed = 10;
  for (const ConvGeom& g : kConvShapes) {
    SCOPED_TRACE(::testing::Message()
                 << g.in_h << "x" << g.in_w << "x" << g.in_c << " -> " << g.out_c);
    ConvData d(g, seed += 7);
    std::vector<float> got(conv_out_size(g), kSentinel), want(got.size()), scale(got.size());
    k().conv3x3_relu(g, d.in.data(), d.w.data(), d.b.data(), got.data(), {0, g.out_h()});
    ref().conv3x3_relu(g, d.in.data(), d.w.data(), d.b.data(), want.data(), {0, g.out_h()});
    ref().conv3x3_relu(g, abs_vec(d.in).data(), abs_vec(d.w).data(), abs_vec(d.b).data(),
                       scale.data(), {0, g.out_h()});
    EXPECT_TRUE(near_scaled(got, want, scale));
    // Not all zero: the ReLU let something through.
    EXPECT_GT(*std::max_element(got.begin(), got.end()), 0.0f);
  }
}

TEST_P(FloatKernelsVsReference, Conv3x3ReluPool) {
  unsigned seed = 20;
  for (const ConvGeom& g : kConvShapes) {
    SCOPED_TRACE(::testing::Message()
                 << g.in_h << "x" << g.in_w << "x" << g.in_c << " -> " << g.out_c);
    ConvData d(g, seed += 7);
    const Range all{0, g.pooled_h()};
    std::vector<float> pool_got(pooled_size(g), kSentinel), pool_want(pool_got.size()),
        pool_scale(pool_got.size());
    std::vector<float> conv_got(conv_out_size(g), kSentinel), conv_want(conv_got.size()),
        conv_scale(conv_got.size());
    const auto ain = abs_vec(d.in), aw = abs_vec(d.w), ab = abs_vec(d.b);
    ref().conv3x3_relu_pool(g, d.in.data(), d.w.data(), d.b.data(), conv_want.data(),
                            pool_want.data(), all);
    ref().conv3x3_relu_pool(g, ain.data(), aw.data(), ab.data(), conv_scale.data(),
                            pool_scale.data(), all);
    // Without conv_out.
    k().conv3x3_relu_pool(g, d.in.data(), d.w.data(), d.b.data(), nullptr, pool_got.data(), all);
    EXPECT_TRUE(near_scaled(pool_got, pool_want, pool_scale));
    // With conv_out: every conv output, odd last row and column included, is written.
    std::fill(pool_got.begin(), pool_got.end(), kSentinel);
    k().conv3x3_relu_pool(g, d.in.data(), d.w.data(), d.b.data(), conv_got.data(), pool_got.data(),
                          all);
    EXPECT_TRUE(near_scaled(pool_got, pool_want, pool_scale));
    EXPECT_TRUE(near_scaled(conv_got, conv_want, conv_scale));
    // The pooled values are exactly the max of the conv values the same call wrote.
    const int ow = g.out_w(), pw = g.pooled_w(), c = g.out_c;
    for (int py = 0; py < g.pooled_h(); ++py)
      for (int px = 0; px < pw; ++px)
        for (int ch = 0; ch < c; ++ch) {
          float m = 0.0f;
          for (int dy = 0; dy < 2; ++dy)
            for (int dx = 0; dx < 2; ++dx)
              m = std::max(m, conv_got[(std::size_t(2 * py + dy) * ow + 2 * px + dx) * c + ch]);
          ASSERT_EQ(m, pool_got[(std::size_t(py) * pw + px) * c + ch]);
        }
  }
}

TEST_P(FloatKernelsVsReference, Maxpool2x2) {
  const int shapes[][3] = {{2, 2, 16}, {5, 7, 32}, {8, 9, 3}, {125, 125, 32}, {6, 6, 1}};
  unsigned seed = 30;
  for (const auto& s : shapes) {
    const int h = s[0], w = s[1], c = s[2];
    const auto in = random_vec(std::size_t(h) * w * c, -1.0f, 1.0f, ++seed);
    std::vector<float> got(std::size_t(h / 2) * (w / 2) * c, kSentinel), want(got.size());
    k().maxpool2x2(h, w, c, in.data(), got.data(), {0, h / 2});
    ref().maxpool2x2(h, w, c, in.data(), want.data(), {0, h / 2});
    EXPECT_TRUE(bit_equal(got, want)) << h << "x" << w << "x" << c;
  }
}

TEST_P(FloatKernelsVsReference, Dense) {
  const int shapes[][2] = {{1, 1},    {15, 3},    {16, 8},  {17, 9},
                           {100, 13}, {1000, 17}, {128, 8}, {4099, 24}};
  unsigned seed = 40;
  for (const auto& s : shapes) {
    const int in = s[0], out = s[1];
    const auto x = random_vec(std::size_t(in), -1.0f, 1.0f, ++seed);
    const auto w = random_vec(std::size_t(in) * out, -0.5f, 0.5f, ++seed);
    const auto b = random_vec(std::size_t(out), -0.5f, 0.5f, ++seed);
    std::vector<float> got(std::size_t(out), kSentinel), want(got.size()), scale(got.size());
    k().dense(in, x.data(), w.data(), b.data(), got.data(), {0, out});
    ref().dense(in, x.data(), w.data(), b.data(), want.data(), {0, out});
    ref().dense(in, abs_vec(x).data(), abs_vec(w).data(), abs_vec(b).data(), scale.data(),
                {0, out});
    EXPECT_TRUE(near_scaled(got, want, scale)) << in << " -> " << out;
  }
}

// Post-ReLU conv outputs with many zeros and exact ties, so "first maximum" and "maximum > 0"
// both matter. The selection is exact: the result must equal the reference bit for bit.
TEST_P(FloatKernelsVsReference, MaxpoolReluBackward) {
  const int shapes[][3] = {{2, 2, 16}, {5, 7, 32}, {9, 8, 3}, {7, 7, 64}, {4, 6, 1}};
  unsigned seed = 50;
  for (const auto& s : shapes) {
    const int h = s[0], w = s[1], c = s[2];
    auto conv = random_vec(std::size_t(h) * w * c, -2.0f, 3.0f, ++seed);
    for (auto& v : conv) v = std::max(0.0f, std::round(v));  // values 0..3: ties everywhere
    const auto dp = random_vec(std::size_t(h / 2) * (w / 2) * c, -1.0f, 1.0f, ++seed);
    std::vector<float> got(conv.size(), kSentinel), want(conv.size(), 0.5f);
    k().maxpool2x2_relu_backward(h, w, c, conv.data(), dp.data(), got.data(), {0, h / 2});
    ref().maxpool2x2_relu_backward(h, w, c, conv.data(), dp.data(), want.data(), {0, h / 2});
    EXPECT_TRUE(bit_equal(got, want)) << h << "x" << w << "x" << c;
  }
}

TEST_P(FloatKernelsVsReference, Conv3x3BackwardWeights) {
  unsigned seed = 60;
  for (const ConvGeom& g : kConvShapes) {
    SCOPED_TRACE(::testing::Message()
                 << g.in_h << "x" << g.in_w << "x" << g.in_c << " -> " << g.out_c);
    const auto in = random_vec(std::size_t(g.in_h) * g.in_w * g.in_c, -1.0f, 1.0f, seed += 3);
    const auto dout = random_vec(conv_out_size(g), -1.0f, 1.0f, seed + 1);
    const std::size_t nw = std::size_t(9) * g.in_c * g.out_c;
    // The whole range and a sub-range (a per-range partial sum).
    for (const Range r : {Range{0, g.out_h()}, Range{1, std::max(1, g.out_h() - 1)}}) {
      std::vector<float> dw(nw, kSentinel), db(std::size_t(g.out_c), kSentinel);
      std::vector<float> dw_ref(nw), db_ref(db.size()), dw_s(nw), db_s(db.size());
      k().conv3x3_backward_weights(g, in.data(), dout.data(), dw.data(), db.data(), r);
      ref().conv3x3_backward_weights(g, in.data(), dout.data(), dw_ref.data(), db_ref.data(), r);
      ref().conv3x3_backward_weights(g, abs_vec(in).data(), abs_vec(dout).data(), dw_s.data(),
                                     db_s.data(), r);
      EXPECT_TRUE(near_scaled(dw, dw_ref, dw_s)) << "rows " << r.begin << ".." << r.end;
      EXPECT_TRUE(near_scaled(db, db_ref, db_s)) << "rows " << r.begin << ".." << r.end;
    }
  }
}

TEST_P(FloatKernelsVsReference, Conv3x3BackwardData) {
  // in_c and out_c multiples of 16 (the fast kernels' constraint).
  const ConvGeom shapes[] = {{3, 3, 16, 16},  {4, 5, 32, 32},   {7, 9, 32, 64}, {9, 20, 48, 48},
                             {6, 17, 16, 80}, {12, 31, 32, 32}, {5, 4, 64, 16}, {3, 30, 32, 32}};
  unsigned seed = 70;
  for (const ConvGeom& g : shapes) {
    SCOPED_TRACE(::testing::Message()
                 << g.in_h << "x" << g.in_w << "x" << g.in_c << " -> " << g.out_c);
    const auto dout = random_vec(conv_out_size(g), -1.0f, 1.0f, seed += 3);
    const auto w = random_vec(std::size_t(9) * g.in_c * g.out_c, -0.5f, 0.5f, seed + 1);
    const std::size_t n = std::size_t(g.in_h) * g.in_w * g.in_c;
    std::vector<float> got(n, kSentinel), want(n), scale(n);
    k().conv3x3_backward_data(g, dout.data(), w.data(), got.data(), {0, g.in_h});
    ref().conv3x3_backward_data(g, dout.data(), w.data(), want.data(), {0, g.in_h});
    ref().conv3x3_backward_data(g, abs_vec(dout).data(), abs_vec(w).data(), scale.data(),
                                {0, g.in_h});
    EXPECT_TRUE(near_scaled(got, want, scale));
  }
}

TEST_P(FloatKernelsVsReference, DenseBackwardSgd) {
  const int shapes[][2] = {{1, 1}, {15, 3}, {16, 4}, {37, 5}, {100, 13}, {1000, 9}, {9000, 6}};
  unsigned seed = 80;
  for (const auto& s : shapes) {
    const int in = s[0], out = s[1];
    SCOPED_TRACE(::testing::Message() << in << " -> " << out);
    const auto x = random_vec(std::size_t(in), -1.0f, 1.0f, ++seed);
    const auto dy = random_vec(std::size_t(out), -1.0f, 1.0f, ++seed);
    const auto w0 = random_vec(std::size_t(in) * out, -0.5f, 0.5f, ++seed);
    const auto v0 = random_vec(std::size_t(in) * out, -0.1f, 0.1f, ++seed);
    const float lr = 0.05f, mu = 0.9f;
    auto w = w0, v = v0, w_ref = w0, v_ref = v0;
    std::vector<float> dx(std::size_t(in), kSentinel), dx_ref(dx.size()), dx_s(dx.size());
    std::vector<float> am(std::size_t(out), 0.0f), am_ref(am.size(), 0.0f);
    k().dense_backward_sgd(in, out, x.data(), dy.data(), w.data(), v.data(), dx.data(), lr, mu,
                           am.data(), {0, in});
    ref().dense_backward_sgd(in, out, x.data(), dy.data(), w_ref.data(), v_ref.data(),
                             dx_ref.data(), lr, mu, am_ref.data(), {0, in});
    {  // scale of dx: sum |w||dy| (weights before the step)
      auto aw = abs_vec(w0), av = v0;
      ref().dense_backward_sgd(in, out, x.data(), abs_vec(dy).data(), aw.data(), av.data(),
                               dx_s.data(), 0.0f, 0.0f, nullptr, {0, in});
    }
    EXPECT_TRUE(near_scaled(dx, dx_ref, dx_s));
    // Element-wise updates: a few roundings of values of size |w| + |v| + |lr g|.
    std::vector<float> ws(w.size()), vs(v.size());
    for (std::size_t i = 0; i < w.size(); ++i) {
      const float lg = std::fabs(lr * dy[i / std::size_t(in)] * x[i % std::size_t(in)]);
      vs[i] = std::fabs(v0[i]) + lg;
      ws[i] = std::fabs(w0[i]) + vs[i] + lg;
    }
    EXPECT_TRUE(near_scaled(v, v_ref, vs));
    EXPECT_TRUE(near_scaled(w, w_ref, ws));
    EXPECT_TRUE(near_scaled(am, am_ref, am_ref));
    // The weights did move.
    EXPECT_NE(w[0], w0[0]);
    // Without dx and absmax: the same weights.
    auto w2 = w0, v2 = v0;
    k().dense_backward_sgd(in, out, x.data(), dy.data(), w2.data(), v2.data(), nullptr, lr, mu,
                           nullptr, {0, in});
    EXPECT_TRUE(bit_equal(w2, w));
    EXPECT_TRUE(bit_equal(v2, v));
  }
}

TEST_P(FloatKernelsVsReference, SgdNesterov) {
  for (const int n : {1, 7, 16, 33, 1000}) {
    const auto g = random_vec(std::size_t(n), -1.0f, 1.0f, 90u + unsigned(n));
    const auto w0 = random_vec(std::size_t(n), -1.0f, 1.0f, 91u + unsigned(n));
    const auto v0 = random_vec(std::size_t(n), -0.2f, 0.2f, 92u + unsigned(n));
    auto w = w0, v = v0, w_ref = w0, v_ref = v0;
    k().sgd_nesterov(g.data(), w.data(), v.data(), 0.01f, 0.9f, {0, n});
    ref().sgd_nesterov(g.data(), w_ref.data(), v_ref.data(), 0.01f, 0.9f, {0, n});
    std::vector<float> ws(static_cast<std::size_t>(n)), vs(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      vs[i] = std::fabs(v0[i]) + 0.01f * std::fabs(g[i]);
      ws[i] = std::fabs(w0[i]) + vs[i] + 0.01f * std::fabs(g[i]);
    }
    EXPECT_TRUE(near_scaled(v, v_ref, vs)) << n;
    EXPECT_TRUE(near_scaled(w, w_ref, ws)) << n;
  }
}

TEST_P(FloatKernelsVsReference, MaxValueAndMaxAbsExactOverEveryRange) {
  for (const int n : {1, 5, 16, 63, 64, 65, 1000}) {
    auto v = random_vec(std::size_t(n), -3.0f, 2.0f, 70u + unsigned(n));
    const int at = n / 3;
    v[std::size_t(at)] = 7.5f;  // the maximum somewhere inside, tails around it
    EXPECT_EQ(k().max_value(v.data(), {0, n}), 7.5f) << n;
    EXPECT_EQ(k().max_value(v.data(), {0, n}), ref().max_value(v.data(), {0, n})) << n;
    // The largest magnitude is a negative value placed elsewhere (when there is room).
    if (n > 3) v[std::size_t(n - 1)] = -9.25f;
    EXPECT_EQ(k().max_abs(v.data(), {0, n}), n > 3 ? 9.25f : 7.5f) << n;
    EXPECT_EQ(k().max_abs(v.data(), {0, n}), ref().max_abs(v.data(), {0, n})) << n;
    EXPECT_EQ(k().max_abs(v.data(), {1, n / 2 + 1}), ref().max_abs(v.data(), {1, n / 2 + 1})) << n;
    if (n > 2) {  // a range that excludes it agrees with the reference on what is left
      EXPECT_EQ(k().max_value(v.data(), {at + 1, n}), ref().max_value(v.data(), {at + 1, n}));
      EXPECT_LT(k().max_value(v.data(), {at + 1, n}), 7.5f);
    }
  }
  float one = -2.0f;
  EXPECT_EQ(k().max_value(&one, {0, 1}), -2.0f);
  EXPECT_EQ(k().max_abs(&one, {0, 1}), 2.0f);
  EXPECT_EQ(k().max_abs(&one, {0, 0}), 0.0f);
  EXPECT_EQ(k().max_value(&one, {0, 0}), -std::numeric_limits<float>::infinity());
}

INSTANTIATE_TEST_SUITE_P(Isa, FloatKernelsVsReference, ::testing::ValuesIn(fast_kernels()),
                         kernel_name);

TEST(FloatKernelsDispatch, BestMatchesBestIsa) {
  const char* want = "portable";
  if (best_isa() == Isa::kAvx512) want = "avx512";
  if (best_isa() == Isa::kAvx2) want = "avx2";
  EXPECT_STREQ(float_kernels_best().name, want);
  EXPECT_STREQ(float_kernels_reference().name, "reference");
  EXPECT_STREQ(float_kernels_portable().name, "portable");
  if (avx2_supported()) {
    EXPECT_STREQ(float_kernels_avx2().name, "avx2");
  }
  if (avx512_supported()) {
    EXPECT_STREQ(float_kernels_avx512().name, "avx512");
  }
}

// Hand-worked Nesterov steps: v = mu v - lr g; w = w + mu v - lr g (lr 0.1, mu 0.9).
//   g 0.5, w 1, v 0.2:  v = 0.18 - 0.05 = 0.13,   w = 1 + 0.117 - 0.05 = 1.067
//     second step:      v = 0.117 - 0.05 = 0.067, w = 1.067 + 0.0603 - 0.05 = 1.0773
//   g -1, w 0, v 0:     v = 0.1,                  w = 0.09 + 0.1 = 0.19
//     second step:      v = 0.09 + 0.1 = 0.19,    w = 0.19 + 0.171 + 0.1 = 0.461
//   g 0, w 2, v -1:     v = -0.9,                 w = 2 - 0.81 = 1.19
//     second step:      v = -0.81,                w = 1.19 - 0.729 = 0.461
TEST(FloatKernelsSgd, NesterovHandWorked) {
  for (const FloatKernels* k : all_kernels()) {
    SCOPED_TRACE(k->name);
    const float g[3] = {0.5f, -1.0f, 0.0f};
    float w[3] = {1.0f, 0.0f, 2.0f}, v[3] = {0.2f, 0.0f, -1.0f};
    k->sgd_nesterov(g, w, v, 0.1f, 0.9f, {0, 3});
    EXPECT_NEAR(v[0], 0.13f, 1e-6f);
    EXPECT_NEAR(w[0], 1.067f, 1e-6f);
    EXPECT_NEAR(v[1], 0.1f, 1e-6f);
    EXPECT_NEAR(w[1], 0.19f, 1e-6f);
    EXPECT_NEAR(v[2], -0.9f, 1e-6f);
    EXPECT_NEAR(w[2], 1.19f, 1e-6f);
    k->sgd_nesterov(g, w, v, 0.1f, 0.9f, {0, 3});
    EXPECT_NEAR(v[0], 0.067f, 1e-6f);
    EXPECT_NEAR(w[0], 1.0773f, 1e-6f);
    EXPECT_NEAR(v[1], 0.19f, 1e-6f);
    EXPECT_NEAR(w[1], 0.461f, 1e-6f);
    EXPECT_NEAR(v[2], -0.81f, 1e-6f);
    EXPECT_NEAR(w[2], 0.461f, 1e-6f);
    // Only the range is touched.
    float w1[3] = {1.0f, 0.0f, 2.0f}, v1[3] = {0.2f, 0.0f, -1.0f};
    k->sgd_nesterov(g, w1, v1, 0.1f, 0.9f, {1, 2});
    EXPECT_EQ(w1[0], 1.0f);
    EXPECT_EQ(v1[2], -1.0f);
    EXPECT_NEAR(w1[1], 0.19f, 1e-6f);
  }
}

// Hand-worked fused dense backward (in 2, out 2, lr 0.1, mu 0.9):
//   x = [2, -1], dy = [0.25, -0.5], w = [[1, 0.5], [-1, 2]], v = [[0.2, 0], [0, -0.1]]
//   dx = [1*0.25 + -1*-0.5, 0.5*0.25 + 2*-0.5] = [0.75, -0.875]   (weights before the step)
//   g = dy x^T = [[0.5, -0.25], [-1, 0.5]]
//   v = [[0.18-0.05, 0+0.025], [0+0.1, -0.09-0.05]] = [[0.13, 0.025], [0.1, -0.14]]
//   w = [[1+0.117-0.05, 0.5+0.0225+0.025], [-1+0.09+0.1, 2-0.126-0.05]]
//     = [[1.067, 0.5475], [-0.81, 1.824]]
//   absmax = [1.067, 1.824]
TEST(FloatKernelsSgd, DenseBackwardHandWorked) {
  for (const FloatKernels* k : all_kernels()) {
    SCOPED_TRACE(k->name);
    const float x[2] = {2.0f, -1.0f}, dy[2] = {0.25f, -0.5f};
    // Whole range in one call, and the two columns in two calls (absmax merged by max).
    for (int calls = 1; calls <= 2; ++calls) {
      float w[4] = {1.0f, 0.5f, -1.0f, 2.0f}, v[4] = {0.2f, 0.0f, 0.0f, -0.1f};
      float dx[2] = {0, 0}, am[2] = {0, 0};
      if (calls == 1) {
        k->dense_backward_sgd(2, 2, x, dy, w, v, dx, 0.1f, 0.9f, am, {0, 2});
      } else {
        k->dense_backward_sgd(2, 2, x, dy, w, v, dx, 0.1f, 0.9f, am, {1, 2});
        EXPECT_EQ(w[0], 1.0f);  // column 0 not touched yet
        EXPECT_EQ(dx[0], 0.0f);
        k->dense_backward_sgd(2, 2, x, dy, w, v, dx, 0.1f, 0.9f, am, {0, 1});
      }
      EXPECT_NEAR(dx[0], 0.75f, 1e-6f);
      EXPECT_NEAR(dx[1], -0.875f, 1e-6f);
      const float vw[4] = {0.13f, 0.025f, 0.1f, -0.14f};
      const float ww[4] = {1.067f, 0.5475f, -0.81f, 1.824f};
      for (int i = 0; i < 4; ++i) {
        EXPECT_NEAR(v[i], vw[i], 1e-6f) << i;
        EXPECT_NEAR(w[i], ww[i], 1e-6f) << i;
      }
      EXPECT_NEAR(am[0], 1.067f, 1e-6f);
      EXPECT_NEAR(am[1], 1.824f, 1e-6f);
    }
  }
}

}  // namespace
}  // namespace bcnav::fw::nn::test
