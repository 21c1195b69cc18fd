// The network's backward pass and update, end to end, against finite differences of its own
// forward pass; and bit-identical training whatever the thread count.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "tests/unit/nn/network/tiny_nets.hpp"

namespace bcnav::fw::nn {
template class Network<test::kTiny>;
template class Network<test::kTinyAuthors>;
}  // namespace bcnav::fw::nn

namespace bcnav::fw::nn {
namespace {

using test::kTiny;
using test::kTinyAuthors;

std::vector<Isa> isas() {
  std::vector<Isa> v{Isa::kPortable};
  if (avx2_supported()) v.push_back(Isa::kAvx2);
  if (avx512_supported()) v.push_back(Isa::kAvx512);
  return v;
}

template <Arch A>
double mse(Network<A>& net, const std::vector<std::uint8_t>& img, const std::vector<float>& t) {
  std::vector<float> out(static_cast<std::size_t>(A.out));
  net.forward(img, out);
  double sum = 0.0;
  for (int i = 0; i < A.out; ++i) {
    const double e = double(out[i]) - double(t[i]);
    sum += e * e;
  }
  return sum / A.out;
}

// With learning rate 1 and momentum 0, one Nesterov step moves every weight by exactly minus
// its gradient, so the step itself exposes the gradient the backward pass computed.
class NetworkGradient : public ::testing::TestWithParam<Isa> {};

TEST_P(NetworkGradient, EveryTensorMatchesFiniteDifferences) {
  NetworkOptions o;
  o.seed = 7;
  o.isa = GetParam();
  o.train.learning_rate = 1.0f;
  o.train.momentum = 0.0f;
  o.train.passes = 1;
  Network<kTiny> net(o);
  const auto img = test::random_image(kTiny, 11);
  const auto target = test::random_target(kTiny, 12);

  const std::vector<float> before(net.params().begin(), net.params().end());
  net.train_step(img, target);
  const std::vector<float> after(net.params().begin(), net.params().end());

  Network<kTiny> probe(o);
  constexpr ParamLayout L = ParamLayout::of(kTiny);
  struct Tensor {
    const char* name;
    std::size_t at, n;
  };
  const Tensor tensors[] = {
      {"conv1_w", L.conv1_w, 9 * 3 * 16},  {"conv1_b", L.conv1_b, 16},
      {"conv2_w", L.conv2_w, 9 * 16 * 16}, {"conv2_b", L.conv2_b, 16},
      {"dense1_w", L.dense1_w, 32 * 8},    {"dense1_b", L.dense1_b, 8},
      {"dense2_w", L.dense2_w, 8 * 4},     {"dense2_b", L.dense2_b, 4},
  };
  // The layout's own tensor table agrees with the one worked out here.
  for (int i = 0; i < 8; ++i) {
    EXPECT_STREQ(L.tensors[i].name, tensors[i].name);
    EXPECT_EQ(L.tensors[i].at, tensors[i].at) << tensors[i].name;
    EXPECT_EQ(L.tensors[i].n, tensors[i].n) << tensors[i].name;
  }
  int checked = 0;
  int significant = 0;
  for (const Tensor& t : tensors) {
    // Every value of the small tensors, a spread of the large ones.
    const std::size_t stride = t.n > 64 ? t.n / 61 : 1;
    for (std::size_t i = 0; i < t.n; i += stride) {
      const std::size_t k = t.at + i;
      const double analytic = double(before[k]) - double(after[k]);
      // A central difference is wrong where the step crosses a ReLU or max-pool switch;
      // such a crossing depends on the step size, so accept agreement at either of two.
      auto numeric_at = [&](float eps) {
        std::memcpy(probe.params().data(), before.data(), before.size() * sizeof(float));
        probe.params()[k] = before[k] + eps;
        const double up = mse(probe, img, target);
        probe.params()[k] = before[k] - eps;
        const double down = mse(probe, img, target);
        return (up - down) / (2.0 * double(eps));
      };
      const double numeric = numeric_at(1e-3f);
      const double tolerance = 2e-5 + 0.03 * std::fabs(numeric);
      if (std::fabs(analytic - numeric) > tolerance) {
        const double numeric2 = numeric_at(2.5e-4f);
        EXPECT_NEAR(analytic, numeric2, 4e-5 + 0.03 * std::fabs(numeric2))
            << t.name << "[" << i << "] isa " << isa_name(GetParam())
            << " (at step 1e-3: " << numeric << ")";
      }
      ++checked;
      if (std::fabs(numeric) > 1e-4) ++significant;
    }
  }
  EXPECT_GT(checked, 200);
  // The check means something only if many gradients are far from zero.
  EXPECT_GT(significant, checked / 4);
}

INSTANTIATE_TEST_SUITE_P(AllIsas, NetworkGradient, ::testing::ValuesIn(isas()),
                         [](const ::testing::TestParamInfo<Isa>& p) {
                           return std::string(isa_name(p.param));
                         });

template <Arch A>
std::vector<float> train_some(int threads, Isa isa, std::uint64_t seed) {
  NetworkOptions o;
  o.seed = seed;
  o.threads = threads;
  o.isa = isa;
  Network<A> net(o);
  for (int s = 0; s < 6; ++s) {
    net.train(test::random_image(A, 100 + s), test::random_target(A, 200 + s));
  }
  return {net.params().begin(), net.params().end()};
}

TEST(NetworkDeterminism, SameBitsWhateverTheThreadCount) {
  for (const Isa isa : isas()) {
    const auto one = train_some<kTinyAuthors>(1, isa, 5);
    EXPECT_EQ(one, train_some<kTinyAuthors>(2, isa, 5)) << isa_name(isa);
    EXPECT_EQ(one, train_some<kTinyAuthors>(3, isa, 5)) << isa_name(isa);
    EXPECT_EQ(one, train_some<kTinyAuthors>(1, isa, 5)) << "rerun, " << isa_name(isa);
    EXPECT_NE(one, train_some<kTinyAuthors>(1, isa, 6)) << "another seed, " << isa_name(isa);
  }
}

TEST(NetworkInit, GlorotUniformLimitsAndZeroBiases) {
  Network<kTiny> net(NetworkOptions{});
  constexpr ParamLayout L = ParamLayout::of(kTiny);
  const auto p = net.params();
  const float limit1 = static_cast<float>(std::sqrt(6.0 / (27 + 144)));
  float max1 = 0.0f;
  for (std::size_t i = 0; i < 9 * 3 * 16; ++i) max1 = std::max(max1, std::fabs(p[L.conv1_w + i]));
  EXPECT_LE(max1, limit1);
  EXPECT_GT(max1, 0.8f * limit1);  // a uniform draw of 432 values reaches near its limit
  for (int i = 0; i < 16; ++i) EXPECT_EQ(p[L.conv1_b + i], 0.0f);
  for (auto v : net.momentum()) ASSERT_EQ(v, 0.0f);
}

TEST(NetworkInput, WrongSizesAreRefusedWithTheReason) {
  Network<kTiny> net(NetworkOptions{});
  std::vector<std::uint8_t> small(kTiny.input_size() - 3);
  std::vector<float> out(4);
  try {
    net.forward(small, out);
    FAIL() << "a short image was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("501 bytes"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("14x12 RGB8"), std::string::npos) << e.what();
  }
  const auto img = test::random_image(kTiny, 1);
  EXPECT_THROW(net.train(img, std::vector<float>(3)), std::invalid_argument);
  EXPECT_THROW(net.train(img, std::vector<float>{0.1f, NAN, 0.2f, 0.3f}), std::invalid_argument);
  EXPECT_THROW(net.forward_int8(img, out), std::logic_error);  // no int8 copy yet
}

TEST(NetworkHandOver, CopiedWeightsGiveTheSameOutputs) {
  NetworkOptions o;
  Network<kTinyAuthors> learner(o);
  o.seed = 99;
  Network<kTinyAuthors> inference(o);
  for (int s = 0; s < 3; ++s) {
    learner.train(test::random_image(kTinyAuthors, s), test::random_target(kTinyAuthors, s));
  }
  inference.copy_weights_from(learner);
  const auto img = test::random_image(kTinyAuthors, 50);
  std::vector<float> a(6), b(6);
  learner.forward(img, a);
  inference.forward(img, b);
  EXPECT_EQ(a, b);
  inference.refresh_int8();
  inference.forward_int8(img, b);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(a[i], b[i], 0.05) << i;
}

TEST(NetworkInt8, RefreshReusingTheUpdatesAbsMaxEqualsARefreshFromScratch) {
  Network<kTinyAuthors> net(NetworkOptions{});
  const auto img = test::random_image(kTinyAuthors, 3);
  net.train(img, test::random_target(kTinyAuthors, 4));
  net.refresh_int8();  // uses the per-row abs-max the fused dense update left
  std::vector<float> reused(6), scratch(6);
  net.forward_int8(img, reused);
  (void)net.params();  // the writable accessor marks the abs-max stale: recomputed below
  net.refresh_int8();
  net.forward_int8(img, scratch);
  EXPECT_EQ(reused, scratch);
}

}  // namespace
}  // namespace bcnav::fw::nn
