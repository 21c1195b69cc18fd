// The fast ConvNet kernels (portable, and AVX2 where the CPU has it) against the reference, at
// awkward shapes: odd sizes, three input channels, several channel blocks.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "firmware_like/nn/convnet/conv_kernels.hpp"
#include "tests/unit/nn/convnet/convnet_test_util.hpp"

namespace bcnav::fw::nn {
namespace {

using test::fast;
using test::random_vec;

void expect_close(const std::vector<float>& a, const std::vector<float>& b, const char* what,
                  const char* kernels) {
  ASSERT_EQ(a.size(), b.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    worst = std::max(worst, std::abs(double(a[i]) - b[i]) / (1.0 + std::abs(double(b[i]))));
  }
  EXPECT_LT(worst, 1e-4) << what << " " << kernels;
}

const ConvS2Geom kShapes[] = {
    {7, 9, 3, 16}, {8, 8, 16, 32}, {5, 6, 32, 16}, {16, 16, 3, 48}, {2, 3, 16, 16}};

TEST(ConvKernels, ForwardMatchesReference) {
  for (const ConvS2Geom& g : kShapes) {
    const auto in = random_vec(std::size_t(g.in_h) * g.in_w * g.in_c, 1);
    const auto w = random_vec(9 * std::size_t(g.in_c) * g.out_c, 2);
    std::vector<float> want(std::size_t(g.out_h()) * g.out_w() * g.out_c);
    conv_kernels_reference().forward(g, in.data(), w.data(), want.data());
    for (const ConvKernels* k : fast()) {
      std::vector<float> got(want.size(), 99.0f);
      k->forward(g, in.data(), w.data(), got.data());
      expect_close(got, want, "forward", k->name);
    }
  }
}

TEST(ConvKernels, BackwardDataMatchesReference) {
  for (const ConvS2Geom& g : kShapes) {
    if (g.in_c % 16 != 0) continue;  // never needed for the image
    const auto d_out = random_vec(std::size_t(g.out_h()) * g.out_w() * g.out_c, 3);
    const auto w = random_vec(9 * std::size_t(g.in_c) * g.out_c, 4);
    std::vector<float> w_t(w.size());
    transpose_weights(g, w.data(), w_t.data());
    std::vector<float> want(std::size_t(g.in_h) * g.in_w * g.in_c);
    conv_kernels_reference().backward_data(g, d_out.data(), w_t.data(), want.data());
    for (const ConvKernels* k : fast()) {
      std::vector<float> got(want.size(), 99.0f);
      k->backward_data(g, d_out.data(), w_t.data(), got.data());
      expect_close(got, want, "backward_data", k->name);
    }
  }
}

TEST(ConvKernels, BackwardWeightsMatchesReferenceAndAccumulates) {
  for (const ConvS2Geom& g : kShapes) {
    const auto in = random_vec(std::size_t(g.in_h) * g.in_w * g.in_c, 5);
    const auto d_out = random_vec(std::size_t(g.out_h()) * g.out_w() * g.out_c, 6);
    const auto start = random_vec(9 * std::size_t(g.in_c) * g.out_c, 7);
    std::vector<float> want = start;
    conv_kernels_reference().backward_weights(g, in.data(), d_out.data(), want.data());
    for (const ConvKernels* k : fast()) {
      std::vector<float> got = start;
      k->backward_weights(g, in.data(), d_out.data(), got.data());
      expect_close(got, want, "backward_weights", k->name);
    }
  }
}

// The reference itself against the definition: the forward is linear in the input, and
// backward_data is its adjoint: <conv(x), y> = <x, conv^T(y)>.
TEST(ConvKernels, BackwardDataIsTheAdjointOfForward) {
  const ConvS2Geom g{9, 7, 16, 16};
  const auto x = random_vec(std::size_t(g.in_h) * g.in_w * g.in_c, 8);
  const auto y = random_vec(std::size_t(g.out_h()) * g.out_w() * g.out_c, 9);
  const auto w = random_vec(9 * std::size_t(g.in_c) * g.out_c, 10);
  std::vector<float> w_t(w.size()), cx(y.size()), cty(x.size());
  transpose_weights(g, w.data(), w_t.data());
  conv_kernels_reference().forward(g, x.data(), w.data(), cx.data());
  conv_kernels_reference().backward_data(g, y.data(), w_t.data(), cty.data());
  double a = 0.0, b = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) a += double(cx[i]) * y[i];
  for (std::size_t i = 0; i < x.size(); ++i) b += double(x[i]) * cty[i];
  EXPECT_NEAR(a, b, 1e-3 * (1.0 + std::abs(a)));
}

}  // namespace
}  // namespace bcnav::fw::nn
