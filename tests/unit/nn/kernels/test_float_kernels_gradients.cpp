// Finite-difference checks of every backward kernel against its forward (reference kernels):
//   conv3x3 weight, bias and input gradients against conv3x3_relu,
//   maxpool2x2 + ReLU backward against relu then maxpool2x2,
//   dense input and weight gradients (from the fused backward + SGD kernel) against dense.
// The loss is L = sum R * forward for a fixed random R, accumulated in double; the analytic
// gradient is the backward kernel with d_out = R.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <vector>

#include "firmware_like/nn/kernels/float_kernels.hpp"
#include "tests/unit/nn/kernels/kernel_test_util.hpp"

namespace bcnav::fw::nn::test {
namespace {

double dot(const std::vector<float>& a, const std::vector<float>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += double(a[i]) * double(b[i]);
  return s;
}

// Central difference of loss() in each element of `p`, against `analytic`.
void check_fd(std::vector<float>& p, const std::vector<float>& analytic,
              const std::function<double()>& loss, float h, double tol, const char* what) {
  ASSERT_EQ(p.size(), analytic.size());
  double max_abs = 0.0;
  for (const float a : analytic) max_abs = std::max(max_abs, double(std::fabs(a)));
  ASSERT_GT(max_abs, 0.0) << what << ": the gradient is all zero";
  for (std::size_t i = 0; i < p.size(); ++i) {
    const float keep = p[i];
    p[i] = keep + h;
    const double up = loss();
    p[i] = keep - h;
    const double down = loss();
    p[i] = keep;
    // The step actually taken in float.
    const double step = double(keep + h) - double(keep - h);
    const double fd = (up - down) / step;
    ASSERT_NEAR(fd, double(analytic[i]), tol * std::max(1.0, max_abs)) << what << " element " << i;
  }
}

const FloatKernels& ref() {
  return float_kernels_reference();
}

// All pre-activations are kept well above 0 (bias +3, small weights) so the ReLU of the forward
// is the identity near the point and the loss is smooth: this checks the linear conv gradients.
TEST(FloatKernelsGradients, ConvWeightsBiasAndInputAgainstFiniteDifferences) {
  for (const ConvGeom& g : {ConvGeom{6, 7, 3, 16}, ConvGeom{5, 6, 16, 32}}) {
    SCOPED_TRACE(::testing::Message()
                 << g.in_h << "x" << g.in_w << "x" << g.in_c << " -> " << g.out_c);
    auto in = random_vec(std::size_t(g.in_h) * g.in_w * g.in_c, -1.0f, 1.0f, 101);
    auto w = random_vec(std::size_t(9) * g.in_c * g.out_c, -0.1f, 0.1f, 102);
    auto b = random_vec(std::size_t(g.out_c), 2.5f, 3.5f, 103);
    const std::size_t nout = std::size_t(g.out_h()) * g.out_w() * g.out_c;
    const auto R = random_vec(nout, -1.0f, 1.0f, 104);
    std::vector<float> out(nout);
    const auto loss = [&] {
      ref().conv3x3_relu(g, in.data(), w.data(), b.data(), out.data(), {0, g.out_h()});
      return dot(out, R);
    };
    loss();
    ASSERT_GT(*std::min_element(out.begin(), out.end()), 0.5f) << "pre-activations must stay > 0";

    std::vector<float> dw(w.size()), db(b.size()), din(in.size());
    ref().conv3x3_backward_weights(g, in.data(), R.data(), dw.data(), db.data(), {0, g.out_h()});
    ref().conv3x3_backward_data(g, R.data(), w.data(), din.data(), {0, g.in_h});
    check_fd(w, dw, loss, 1e-2f, 1e-3, "dw");
    check_fd(b, db, loss, 1e-2f, 1e-3, "db");
    check_fd(in, din, loss, 1e-2f, 1e-3, "d_in");
  }
}

// The chain the network uses for a conv layer: pooled = maxpool(relu(conv)), gradient through
// maxpool2x2_relu_backward then the conv backward kernels. Pre-activations on a grid 0.01 apart,
// away from 0, keep every pooling choice and ReLU fixed under a 1e-3 step.
TEST(FloatKernelsGradients, MaxpoolReluBackwardAgainstFiniteDifferences) {
  const int h = 5, w = 7, c = 16;  // odd height and width: the last row and column are dropped
  const std::size_t n = std::size_t(h) * w * c;
  std::vector<float> z(n);
  {
    auto r = random_vec(n, 0.0f, 1.0f, 105);
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b2) { return r[a] < r[b2]; });
    // Distinct values (k + 0.5) * 0.01 - 2: about a third negative, none within 0.005 of 0.
    for (std::size_t k = 0; k < n; ++k) z[order[k]] = (float(k) + 0.5f) * 0.01f - 2.0f;
  }
  const std::size_t np = std::size_t(h / 2) * (w / 2) * c;
  const auto R = random_vec(np, -1.0f, 1.0f, 106);
  std::vector<float> a(n), pooled(np);
  const auto loss = [&] {
    for (std::size_t i = 0; i < n; ++i) a[i] = std::max(0.0f, z[i]);
    ref().maxpool2x2(h, w, c, a.data(), pooled.data(), {0, h / 2});
    return dot(pooled, R);
  };
  loss();
  std::vector<float> dz(n, kSentinel);
  ref().maxpool2x2_relu_backward(h, w, c, a.data(), R.data(), dz.data(), {0, h / 2});
  EXPECT_EQ(std::count(dz.begin(), dz.end(), kSentinel), 0);
  check_fd(z, dz, loss, 1e-3f, 1e-3, "d_conv");
  // And the fast kernels agree exactly on this input.
  for (const FloatKernels* k : fast_kernels()) {
    std::vector<float> dzk(n, kSentinel);
    k->maxpool2x2_relu_backward(h, w, c, a.data(), R.data(), dzk.data(), {0, h / 2});
    EXPECT_TRUE(bit_equal(dzk, dz)) << k->name;
  }
}

// Ties go to the first maximum in row-major order; a window whose maximum is 0 passes nothing.
TEST(FloatKernelsGradients, MaxpoolReluBackwardTiesAndZeros) {
  // One 2x2 window per channel, 16 channels; channel c has the pattern below (row-major).
  const int h = 2, w = 2, c = 16;
  std::vector<float> conv(std::size_t(h) * w * c, 0.0f);
  const float patterns[4][4] = {{1, 1, 1, 1}, {0, 2, 2, 1}, {0, 0, 0, 0}, {0, 0, 1, 1}};
  const int want_pos[4] = {0, 1, -1, 2};
  for (int ch = 0; ch < c; ++ch)
    for (int p = 0; p < 4; ++p) conv[std::size_t(p) * c + ch] = patterns[ch % 4][p];
  std::vector<float> dp(static_cast<std::size_t>(c));
  for (int ch = 0; ch < c; ++ch) dp[ch] = float(ch + 1);
  for (const FloatKernels* k : all_kernels()) {
    SCOPED_TRACE(k->name);
    std::vector<float> d(conv.size(), kSentinel);
    k->maxpool2x2_relu_backward(h, w, c, conv.data(), dp.data(), d.data(), {0, 1});
    for (int ch = 0; ch < c; ++ch)
      for (int p = 0; p < 4; ++p)
        EXPECT_EQ(d[std::size_t(p) * c + ch], p == want_pos[ch % 4] ? dp[ch] : 0.0f)
            << "channel " << ch << " position " << p;
  }
}

// dense: dx with lr = mu = 0 (the weights must not change), dW as -v after one step from v = 0
// with lr = 1, mu = 0 (v = -g exactly), db = dy.
TEST(FloatKernelsGradients, DenseAgainstFiniteDifferences) {
  const int in = 37, out = 5;
  auto x = random_vec(std::size_t(in), -1.0f, 1.0f, 107);
  auto w = random_vec(std::size_t(in) * out, -0.5f, 0.5f, 108);
  auto b = random_vec(std::size_t(out), -0.5f, 0.5f, 109);
  const auto R = random_vec(std::size_t(out), -1.0f, 1.0f, 110);
  std::vector<float> y(static_cast<std::size_t>(out));
  const auto loss = [&] {
    ref().dense(in, x.data(), w.data(), b.data(), y.data(), {0, out});
    return dot(y, R);
  };
  for (const FloatKernels* k : all_kernels()) {
    SCOPED_TRACE(k->name);
    std::vector<float> dx(x.size()), v(w.size(), 0.0f);
    auto wk = w;
    k->dense_backward_sgd(in, out, x.data(), R.data(), wk.data(), v.data(), dx.data(), 0.0f, 0.0f,
                          nullptr, {0, in});
    EXPECT_TRUE(bit_equal(wk, w));
    check_fd(x, dx, loss, 1e-2f, 1e-3, "dx");
    std::vector<float> dw(w.size());
    std::fill(v.begin(), v.end(), 0.0f);
    k->dense_backward_sgd(in, out, x.data(), R.data(), wk.data(), v.data(), nullptr, 1.0f, 0.0f,
                          nullptr, {0, in});
    for (std::size_t i = 0; i < v.size(); ++i) dw[i] = -v[i];
    check_fd(w, dw, loss, 1e-2f, 1e-3, "dW");
    std::vector<float> db(R.begin(), R.end());
    check_fd(b, db, loss, 1e-2f, 1e-3, "db");
  }
}

// The fast conv backward kernels against finite differences too (they are also compared with
// the reference elsewhere; this ties them to the forward directly).
TEST(FloatKernelsGradients, FastConvBackwardAgainstFiniteDifferences) {
  const ConvGeom g{5, 7, 16, 32};
  auto in = random_vec(std::size_t(g.in_h) * g.in_w * g.in_c, -1.0f, 1.0f, 111);
  auto w = random_vec(std::size_t(9) * g.in_c * g.out_c, -0.1f, 0.1f, 112);
  auto b = random_vec(std::size_t(g.out_c), 2.5f, 3.5f, 113);
  const std::size_t nout = std::size_t(g.out_h()) * g.out_w() * g.out_c;
  const auto R = random_vec(nout, -1.0f, 1.0f, 114);
  std::vector<float> out(nout);
  for (const FloatKernels* k : fast_kernels()) {
    SCOPED_TRACE(k->name);
    const auto loss = [&] {
      k->conv3x3_relu(g, in.data(), w.data(), b.data(), out.data(), {0, g.out_h()});
      return dot(out, R);
    };
    loss();
    ASSERT_GT(*std::min_element(out.begin(), out.end()), 0.5f);
    std::vector<float> dw(w.size()), db(b.size()), din(in.size());
    k->conv3x3_backward_weights(g, in.data(), R.data(), dw.data(), db.data(), {0, g.out_h()});
    k->conv3x3_backward_data(g, R.data(), w.data(), din.data(), {0, g.in_h});
    check_fd(w, dw, loss, 1e-2f, 1e-3, "dw");
    check_fd(b, db, loss, 1e-2f, 1e-3, "db");
    check_fd(in, din, loss, 1e-2f, 1e-3, "d_in");
  }
}

}  // namespace
}  // namespace bcnav::fw::nn::test
