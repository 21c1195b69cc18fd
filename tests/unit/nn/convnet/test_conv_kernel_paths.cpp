// The register-blocked conv kernels take different paths by shape - a 3-channel first layer
// with 32 or more filters, maps of 2 x 2 and 4 x 4 pixels, tiles that wrap rows or end early,
// the rectangle / border split of the weight gradient - so each path is checked here against
// the reference on shapes that reach it (conv_arch(8)'s own layers among them), for bits that
// do not depend on what the output buffers held, and, through a small network that uses those
// paths, the minibatch gradient against finite differences.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "firmware_like/nn/convnet/conv_kernels.hpp"
#include "firmware_like/nn/convnet/convnet.hpp"
#include "tests/unit/nn/convnet/convnet_test_util.hpp"

namespace bcnav::fw::nn {
namespace {

using test::fast;
using test::random_vec;

std::string name_of(const ConvS2Geom& g) {
  return std::to_string(g.in_h) + "x" + std::to_string(g.in_w) + "x" + std::to_string(g.in_c) +
         " > " + std::to_string(g.out_c);
}

// Worst |a - b| / (1 + |b|); NaN (an element never written) counts as infinitely wrong.
double worst_error(const std::vector<float>& a, const std::vector<float>& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double e = std::abs(double(a[i]) - b[i]) / (1.0 + std::abs(double(b[i])));
    worst = std::isnan(e) ? std::numeric_limits<double>::infinity() : std::max(worst, e);
  }
  return worst;
}

// clang-format off
const ConvS2Geom kPaths[] = {
    // conv_arch(8)'s five layers
    {64, 64, 3, 32}, {32, 32, 32, 32}, {16, 16, 32, 64}, {8, 8, 64, 64}, {4, 4, 64, 128},
    {9, 11, 3, 32},   // 3 channels, all filters in one tile, odd sizes
    {6, 6, 3, 64},    // 3 channels, two filter blocks
    {10, 10, 3, 48},  // 3 channels, filters not a multiple of 32: the general tiles
    {3, 3, 16, 32},   // a 2 x 2 output from an odd input
    {7, 7, 32, 16},   // a 4 x 4 output from an odd input
    {5, 12, 16, 32},  // not square: tiles wrap rows
    {1, 5, 16, 16},   // one input row: every tap row but one outside
    {2, 2, 16, 16},   // one output pixel
};
// clang-format on

TEST(ConvKernelPaths, EveryPathMatchesTheReference) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (const ConvS2Geom& g : kPaths) {
    const std::size_t in_n = std::size_t(g.in_h) * g.in_w * g.in_c;
    const std::size_t out_n = std::size_t(g.out_h()) * g.out_w() * g.out_c;
    const auto in = random_vec(in_n, 21);
    const auto w = random_vec(9 * std::size_t(g.in_c) * g.out_c, 22);
    const auto d_out = random_vec(out_n, 23);
    const auto dw0 = random_vec(w.size(), 24);
    std::vector<float> w_t(w.size());
    transpose_weights(g, w.data(), w_t.data());
    std::vector<float> want_fwd(out_n), want_dw = dw0, want_din(in_n);
    conv_kernels_reference().forward(g, in.data(), w.data(), want_fwd.data());
    conv_kernels_reference().backward_weights(g, in.data(), d_out.data(), want_dw.data());
    if (g.in_c % 16 == 0) {
      conv_kernels_reference().backward_data(g, d_out.data(), w_t.data(), want_din.data());
    }
    for (const ConvKernels* k : fast()) {
      std::vector<float> fwd(out_n, nan), dw = dw0, din(in_n, nan);
      k->forward(g, in.data(), w.data(), fwd.data());
      EXPECT_LT(worst_error(fwd, want_fwd), 1e-4) << "forward " << name_of(g) << " " << k->name;
      k->backward_weights(g, in.data(), d_out.data(), dw.data());
      EXPECT_LT(worst_error(dw, want_dw), 1e-4)
          << "backward_weights " << name_of(g) << " " << k->name;
      if (g.in_c % 16 == 0) {
        k->backward_data(g, d_out.data(), w_t.data(), din.data());
        EXPECT_LT(worst_error(din, want_din), 1e-4)
            << "backward_data " << name_of(g) << " " << k->name;
      }
    }
  }
}

// The outputs are written, not read (forward, backward_data) or added to exactly once per call
// (backward_weights): the same inputs give the same bits whatever the buffers held, call after
// call.
TEST(ConvKernelPaths, SameInputsSameBitsWhateverTheBuffersHeld) {
  for (const ConvS2Geom& g : kPaths) {
    if (g.in_c % 16 != 0) continue;
    const std::size_t in_n = std::size_t(g.in_h) * g.in_w * g.in_c;
    const std::size_t out_n = std::size_t(g.out_h()) * g.out_w() * g.out_c;
    const auto in = random_vec(in_n, 31);
    const auto w = random_vec(9 * std::size_t(g.in_c) * g.out_c, 32);
    const auto d_out = random_vec(out_n, 33);
    std::vector<float> w_t(w.size());
    transpose_weights(g, w.data(), w_t.data());
    for (const ConvKernels* k : fast()) {
      std::vector<float> f1(out_n, 7.0f), f2(out_n, -3.0f), d1(in_n, 1e9f), d2(in_n, -0.0f);
      std::vector<float> w1(w.size(), 0.5f), w2(w.size(), 0.5f);
      k->forward(g, in.data(), w.data(), f1.data());
      k->forward(g, in.data(), w.data(), f2.data());
      k->backward_data(g, d_out.data(), w_t.data(), d1.data());
      k->backward_data(g, d_out.data(), w_t.data(), d2.data());
      k->backward_weights(g, in.data(), d_out.data(), w1.data());
      k->backward_weights(g, in.data(), d_out.data(), w2.data());
      EXPECT_EQ(f1, f2) << name_of(g) << " " << k->name;
      EXPECT_EQ(d1, d2) << name_of(g) << " " << k->name;
      EXPECT_EQ(w1, w2) << name_of(g) << " " << k->name;
      EXPECT_NE(w1, std::vector<float>(w.size(), 0.5f)) << "nothing accumulated, " << k->name;
    }
  }
}

// conv_arch's shape rules at a 16-pixel input: 3 channels into 32 filters, then maps of 8, 4
// and 2 pixels, so the network's gradient runs through the fast paths checked above.
ConvNetArch small_paths_arch() {
  ConvNetArch a;
  a.in = 16;
  a.layers = 4;
  a.channels = {32, 32, 64, 64, 0, 0};
  a.head = 16;
  a.out = 3;
  return a;
}

void check_gradient(Isa isa) {
  const ConvNetArch a = small_paths_arch();
  ConvNet net(a, test::sgd_unit_step(isa, 3));
  std::mt19937 gen(9);
  std::vector<std::uint8_t> rgb;
  std::vector<float> target;
  test::batch_of(a.in, 3, gen, rgb, target);
  for (float& t : target) t = 0.2f + 0.6f * t;
  const ConvNetLayout L = ConvNetLayout::of(a);
  std::vector<std::size_t> probe;
  for (int l = 0; l < a.layers; ++l) {
    for (const std::size_t i : {std::size_t(1), L.conv_w[l].n / 2 + 3, L.conv_w[l].n - 2}) {
      probe.push_back(L.conv_w[l].at + i);
    }
    probe.push_back(L.bn_gamma[l].at + 5);
  }
  probe.push_back(L.head_w.at + 40);
  probe.push_back(L.out_w.at + 7);
  const int significant =
      test::expect_gradient_matches_finite_differences(net, rgb, target, 3, probe, isa_name(isa));
  // The comparison means something only if the gradients are not all about zero.
  EXPECT_GT(significant, static_cast<int>(probe.size()) / 2);
}

TEST(ConvKernelPaths, NetworkGradientMatchesFiniteDifferencesPortable) {
  check_gradient(Isa::kPortable);
}

TEST(ConvKernelPaths, NetworkGradientMatchesFiniteDifferencesBestIsa) {
  check_gradient(best_isa());
}

}  // namespace
}  // namespace bcnav::fw::nn
