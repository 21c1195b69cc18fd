// Split invariance: for every kernel table (the reference included), computing a range in 1, 2,
// 3 or 7 parts gives bit-identical outputs, and a call writes only the outputs of its range.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#include "firmware_like/nn/kernels/float_kernels.hpp"
#include "firmware_like/nn/thread_pool.hpp"
#include "tests/unit/nn/kernels/kernel_test_util.hpp"

namespace bcnav::fw::nn::test {
namespace {

constexpr int kParts[] = {1, 2, 3, 7};

class FloatKernelsSplit : public ::testing::TestWithParam<const FloatKernels*> {
 protected:
  const FloatKernels& k() const { return *GetParam(); }
};

// Runs `call(range, out)` for `parts` near-equal parts of [0, n) into one buffer; checks on the
// way that each part alone writes exactly [elems_begin(part), elems_end(part)).
template <class Call, class Span>
std::vector<float> run_split(int n, int parts, std::size_t size, Call call, Span span) {
  std::vector<float> out(size, kSentinel);
  for (int p = 0; p < parts; ++p) {
    const Range r = split(Range{0, n}, p, parts);
    std::vector<float> alone(size, kSentinel);
    call(r, alone);
    const auto [b, e] = span(r);
    EXPECT_TRUE(untouched_outside(alone, b, e, kSentinel)) << "part " << p << " of " << parts;
    call(r, out);
  }
  return out;
}

const ConvGeom kShapes[] = {{17, 19, 3, 32}, {16, 13, 32, 64}, {15, 30, 32, 48}};

TEST_P(FloatKernelsSplit, Conv3x3Relu) {
  for (const ConvGeom& g : kShapes) {
    const auto in = random_vec(std::size_t(g.in_h) * g.in_w * g.in_c, -1, 1, 1);
    const auto w = random_vec(std::size_t(9) * g.in_c * g.out_c, -0.5f, 0.5f, 2);
    const auto b = random_vec(std::size_t(g.out_c), -0.3f, 0.3f, 3);
    const std::size_t row = std::size_t(g.out_w()) * g.out_c;
    std::vector<float> first;
    for (const int parts : kParts) {
      auto out = run_split(
          g.out_h(), parts, row * g.out_h(),
          [&](Range r, std::vector<float>& o) {
            k().conv3x3_relu(g, in.data(), w.data(), b.data(), o.data(), r);
          },
          [&](Range r) {
            return std::pair{r.begin * row, r.end * row};
          });
      if (first.empty()) first = out;
      EXPECT_TRUE(bit_equal(out, first)) << parts << " parts";
      EXPECT_EQ(std::count(out.begin(), out.end(), kSentinel), 0);  // fully written
    }
  }
}

TEST_P(FloatKernelsSplit, Conv3x3ReluPool) {
  for (const ConvGeom& g : kShapes) {
    const auto in = random_vec(std::size_t(g.in_h) * g.in_w * g.in_c, -1, 1, 4);
    const auto w = random_vec(std::size_t(9) * g.in_c * g.out_c, -0.5f, 0.5f, 5);
    const auto b = random_vec(std::size_t(g.out_c), -0.3f, 0.3f, 6);
    const int ph = g.pooled_h();
    const std::size_t prow = std::size_t(g.pooled_w()) * g.out_c;
    const std::size_t crow = std::size_t(g.out_w()) * g.out_c;
    std::vector<float> first_p, first_c;
    for (const int parts : kParts) {
      auto pooled = run_split(
          ph, parts, prow * ph,
          [&](Range r, std::vector<float>& o) {
            k().conv3x3_relu_pool(g, in.data(), w.data(), b.data(), nullptr, o.data(), r);
          },
          [&](Range r) {
            return std::pair{r.begin * prow, r.end * prow};
          });
      std::vector<float> scratch(prow * ph);
      auto conv = run_split(
          ph, parts, crow * g.out_h(),
          [&](Range r, std::vector<float>& o) {
            k().conv3x3_relu_pool(g, in.data(), w.data(), b.data(), o.data(), scratch.data(), r);
          },
          [&](Range r) {
            const int end = r.end == ph ? g.out_h() : 2 * r.end;  // odd last row: last part
            return std::pair{2 * r.begin * crow, end * crow};
          });
      EXPECT_TRUE(bit_equal(scratch, pooled)) << parts << " parts";
      if (first_p.empty()) {
        first_p = pooled;
        first_c = conv;
      }
      EXPECT_TRUE(bit_equal(pooled, first_p)) << parts << " parts";
      EXPECT_TRUE(bit_equal(conv, first_c)) << parts << " parts";
      EXPECT_EQ(std::count(conv.begin(), conv.end(), kSentinel), 0);
    }
  }
}

TEST_P(FloatKernelsSplit, Maxpool2x2) {
  const int h = 15, w = 11, c = 32;
  const auto in = random_vec(std::size_t(h) * w * c, -1, 1, 7);
  const std::size_t prow = std::size_t(w / 2) * c;
  std::vector<float> first;
  for (const int parts : kParts) {
    auto out = run_split(
        h / 2, parts, prow * (h / 2),
        [&](Range r, std::vector<float>& o) { k().maxpool2x2(h, w, c, in.data(), o.data(), r); },
        [&](Range r) {
          return std::pair{r.begin * prow, r.end * prow};
        });
    if (first.empty()) first = out;
    EXPECT_TRUE(bit_equal(out, first)) << parts << " parts";
  }
}

TEST_P(FloatKernelsSplit, Dense) {
  for (const int in : {37, 1000, 4096}) {
    const int out = 23;
    const auto x = random_vec(std::size_t(in), -1, 1, 8);
    const auto w = random_vec(std::size_t(in) * out, -0.5f, 0.5f, 9);
    const auto b = random_vec(std::size_t(out), -0.5f, 0.5f, 10);
    std::vector<float> first;
    for (const int parts : kParts) {
      auto y = run_split(
          out, parts, std::size_t(out),
          [&](Range r, std::vector<float>& o) {
            k().dense(in, x.data(), w.data(), b.data(), o.data(), r);
          },
          [&](Range r) {
            return std::pair{std::size_t(r.begin), std::size_t(r.end)};
          });
      if (first.empty()) first = y;
      EXPECT_TRUE(bit_equal(y, first)) << in << ", " << parts << " parts";
    }
  }
}

TEST_P(FloatKernelsSplit, MaxpoolReluBackward) {
  const int h = 15, w = 13, c = 32;
  auto conv = random_vec(std::size_t(h) * w * c, -1, 2, 11);
  for (auto& v : conv) v = std::max(0.0f, v);
  const auto dp = random_vec(std::size_t(h / 2) * (w / 2) * c, -1, 1, 12);
  const std::size_t row = std::size_t(w) * c;
  std::vector<float> first;
  for (const int parts : kParts) {
    auto d = run_split(
        h / 2, parts, row * h,
        [&](Range r, std::vector<float>& o) {
          k().maxpool2x2_relu_backward(h, w, c, conv.data(), dp.data(), o.data(), r);
        },
        [&](Range r) {
          const int end = r.end == h / 2 ? h : 2 * r.end;
          return std::pair{2 * r.begin * row, end * row};
        });
    if (first.empty()) first = d;
    EXPECT_TRUE(bit_equal(d, first)) << parts << " parts";
    EXPECT_EQ(std::count(d.begin(), d.end(), kSentinel), 0);
  }
}

TEST_P(FloatKernelsSplit, Conv3x3BackwardData) {
  for (const ConvGeom& g :
       {ConvGeom{17, 19, 32, 32}, ConvGeom{12, 15, 48, 64}, ConvGeom{9, 30, 16, 16}}) {
    const auto dout = random_vec(std::size_t(g.out_h()) * g.out_w() * g.out_c, -1, 1, 13);
    const auto w = random_vec(std::size_t(9) * g.in_c * g.out_c, -0.5f, 0.5f, 14);
    const std::size_t row = std::size_t(g.in_w) * g.in_c;
    std::vector<float> first;
    for (const int parts : kParts) {
      auto d = run_split(
          g.in_h, parts, row * g.in_h,
          [&](Range r, std::vector<float>& o) {
            k().conv3x3_backward_data(g, dout.data(), w.data(), o.data(), r);
          },
          [&](Range r) {
            return std::pair{r.begin * row, r.end * row};
          });
      if (first.empty()) first = d;
      EXPECT_TRUE(bit_equal(d, first)) << parts << " parts";
    }
  }
}

// The weight gradient of a range is a per-range partial sum (the caller adds the parts in a
// fixed order): the same range always gives the same bits, and the parts add up to the whole.
TEST_P(FloatKernelsSplit, Conv3x3BackwardWeightsParts) {
  for (const ConvGeom& g : kShapes) {
    const auto in = random_vec(std::size_t(g.in_h) * g.in_w * g.in_c, -1, 1, 15);
    const auto dout = random_vec(std::size_t(g.out_h()) * g.out_w() * g.out_c, -1, 1, 16);
    const std::size_t nw = std::size_t(9) * g.in_c * g.out_c;
    std::vector<float> whole(nw), whole_b(std::size_t(g.out_c));
    k().conv3x3_backward_weights(g, in.data(), dout.data(), whole.data(), whole_b.data(),
                                 {0, g.out_h()});
    std::vector<float> scale(nw), scale_b(whole_b.size());
    float_kernels_reference().conv3x3_backward_weights(
        g, abs_vec(in).data(), abs_vec(dout).data(), scale.data(), scale_b.data(), {0, g.out_h()});
    for (const int parts : kParts) {
      std::vector<double> sum(nw, 0.0), sum_b(whole_b.size(), 0.0);
      for (int p = 0; p < parts; ++p) {
        const Range r = split(Range{0, g.out_h()}, p, parts);
        std::vector<float> dw(nw, kSentinel), db(whole_b.size(), kSentinel), dw2(nw),
            db2(db.size());
        k().conv3x3_backward_weights(g, in.data(), dout.data(), dw.data(), db.data(), r);
        k().conv3x3_backward_weights(g, in.data(), dout.data(), dw2.data(), db2.data(), r);
        EXPECT_TRUE(bit_equal(dw, dw2));
        EXPECT_TRUE(bit_equal(db, db2));
        for (std::size_t i = 0; i < nw; ++i) sum[i] += dw[i];
        for (std::size_t i = 0; i < db.size(); ++i) sum_b[i] += db[i];
      }
      std::vector<float> sumf(sum.begin(), sum.end()), sumf_b(sum_b.begin(), sum_b.end());
      EXPECT_TRUE(near_scaled(sumf, whole, scale)) << parts << " parts";
      EXPECT_TRUE(near_scaled(sumf_b, whole_b, scale_b)) << parts << " parts";
    }
    // An empty range gives zeros.
    std::vector<float> dw(nw, kSentinel), db(whole_b.size(), kSentinel);
    k().conv3x3_backward_weights(g, in.data(), dout.data(), dw.data(), db.data(), {3, 3});
    EXPECT_EQ(std::count(dw.begin(), dw.end(), 0.0f), std::ptrdiff_t(nw));
    EXPECT_EQ(std::count(db.begin(), db.end(), 0.0f), std::ptrdiff_t(db.size()));
  }
}

TEST_P(FloatKernelsSplit, DenseBackwardSgd) {
  for (const int in : {37, 1000, 20000}) {
    const int out = 6;
    const auto x = random_vec(std::size_t(in), -1, 1, 17);
    const auto dy = random_vec(std::size_t(out), -1, 1, 18);
    const auto w0 = random_vec(std::size_t(in) * out, -0.5f, 0.5f, 19);
    const auto v0 = random_vec(std::size_t(in) * out, -0.1f, 0.1f, 20);
    std::vector<float> first_w, first_v, first_dx, first_am;
    for (const int parts : kParts) {
      auto w = w0, v = v0;
      std::vector<float> dx(std::size_t(in), kSentinel), am(std::size_t(out), 0.0f);
      for (int p = 0; p < parts; ++p) {
        const Range r = split(Range{0, in}, p, parts);
        std::vector<float> am_part(std::size_t(out), 0.0f);  // one absmax buffer per part
        auto dx_alone = std::vector<float>(std::size_t(in), kSentinel);
        auto w_alone = w0, v_alone = v0;
        std::vector<float> am_alone(std::size_t(out), 0.0f);
        k().dense_backward_sgd(in, out, x.data(), dy.data(), w_alone.data(), v_alone.data(),
                               dx_alone.data(), 0.01f, 0.9f, am_alone.data(), r);
        EXPECT_TRUE(
            untouched_outside(dx_alone, std::size_t(r.begin), std::size_t(r.end), kSentinel));
        for (int o = 0; o < out; ++o)
          for (int i = 0; i < in; ++i) {
            const std::size_t kk = std::size_t(o) * in + i;
            if (i < r.begin || i >= r.end) {
              ASSERT_EQ(w_alone[kk], w0[kk]);
              ASSERT_EQ(v_alone[kk], v0[kk]);
            }
          }
        k().dense_backward_sgd(in, out, x.data(), dy.data(), w.data(), v.data(), dx.data(), 0.01f,
                               0.9f, am_part.data(), r);
        for (int o = 0; o < out; ++o) am[o] = std::max(am[o], am_part[o]);
      }
      if (first_w.empty()) {
        first_w = w;
        first_v = v;
        first_dx = dx;
        first_am = am;
      }
      EXPECT_TRUE(bit_equal(w, first_w)) << parts << " parts";
      EXPECT_TRUE(bit_equal(v, first_v)) << parts << " parts";
      EXPECT_TRUE(bit_equal(dx, first_dx)) << parts << " parts";
      EXPECT_TRUE(bit_equal(am, first_am)) << parts << " parts";
    }
  }
}

TEST_P(FloatKernelsSplit, SgdNesterov) {
  const int n = 1001;
  const auto g = random_vec(std::size_t(n), -1, 1, 21);
  const auto w0 = random_vec(std::size_t(n), -1, 1, 22);
  const auto v0 = random_vec(std::size_t(n), -0.1f, 0.1f, 23);
  std::vector<float> first_w, first_v;
  for (const int parts : kParts) {
    auto w = w0, v = v0;
    for (int p = 0; p < parts; ++p) {
      const Range r = split(Range{0, n}, p, parts);
      k().sgd_nesterov(g.data(), w.data(), v.data(), 0.01f, 0.9f, r);
    }
    if (first_w.empty()) {
      first_w = w;
      first_v = v;
    }
    EXPECT_TRUE(bit_equal(w, first_w)) << parts << " parts";
    EXPECT_TRUE(bit_equal(v, first_v)) << parts << " parts";
  }
}

INSTANTIATE_TEST_SUITE_P(Isa, FloatKernelsSplit, ::testing::ValuesIn(all_kernels()), kernel_name);

}  // namespace
}  // namespace bcnav::fw::nn::test
