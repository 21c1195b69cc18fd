// Data augmentation: each operation moves an image the documented way (worked by hand where it
// can be), the flip mirrors boundary cells exactly, draws are deterministic for a seed, in place
// equals out of place, and the text form parses, describes and rejects as documented.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "firmware_like/learn/augment.hpp"

namespace bcnav::fw::learn {
namespace {

using Image = std::vector<std::uint8_t>;

// A colourful image with every channel in 40..215 (away from clipping), different per pixel.
Image pattern(int w, int h) {
  Image img(static_cast<std::size_t>(w * h * 3));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>((y * w + x) * 3);
      img[i + 0] = static_cast<std::uint8_t>(40 + (x * 37 + y * 11) % 176);
      img[i + 1] = static_cast<std::uint8_t>(40 + (x * 13 + y * 29 + 50) % 176);
      img[i + 2] = static_cast<std::uint8_t>(40 + (x * 7 + y * 43 + 100) % 176);
    }
  }
  return img;
}

Image flat(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  Image img(static_cast<std::size_t>(w * h * 3));
  for (std::size_t i = 0; i < img.size(); i += 3) {
    img[i] = r;
    img[i + 1] = g;
    img[i + 2] = b;
  }
  return img;
}

double mean(const Image& img) {
  double s = 0.0;
  for (const auto v : img) s += v;
  return s / static_cast<double>(img.size());
}

double luminance_sd(const Image& img) {
  std::vector<double> y;
  for (std::size_t i = 0; i < img.size(); i += 3) {
    y.push_back(0.299 * img[i] + 0.587 * img[i + 1] + 0.114 * img[i + 2]);
  }
  double m = 0.0;
  for (const double v : y) m += v;
  m /= static_cast<double>(y.size());
  double var = 0.0;
  for (const double v : y) var += (v - m) * (v - m);
  return std::sqrt(var / static_cast<double>(y.size()));
}

// Mean over pixels of max(R,G,B) - min(R,G,B).
double mean_spread(const Image& img) {
  double s = 0.0;
  for (std::size_t i = 0; i < img.size(); i += 3) {
    const auto [lo, hi] = std::minmax({img[i], img[i + 1], img[i + 2]});
    s += hi - lo;
  }
  return s / static_cast<double>(img.size() / 3);
}

AugmentConfig none() {
  AugmentConfig c;
  EXPECT_FALSE(parse_augment("none", c).has_value());
  return c;
}

Image apply(const AugmentParams& p, const Image& in, int w, int h, std::uint64_t seed = 1) {
  Image out(in.size());
  nn::Rng rng(seed);
  apply_augment(p, rng, w, h, in, out);
  return out;
}

const std::vector<float> kCells8{0.0f, 0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f, 0.7f};

TEST(Augment, FlipMirrorsPixelsExactlyAndCells) {
  AugmentConfig c = none();
  c.flip = 1.0f;
  for (const int w : {5, 6}) {
    const int h = 3;
    const Image in = pattern(w, h);
    Image out(in.size());
    std::vector<float> cells(8);
    nn::Rng rng(7);
    augment(c, rng, w, h, in, out, kCells8, cells, true);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        for (int k = 0; k < 3; ++k) {
          EXPECT_EQ(out[static_cast<std::size_t>((y * w + x) * 3 + k)],
                    in[static_cast<std::size_t>((y * w + (w - 1 - x)) * 3 + k)])
              << "w " << w << " x " << x << " y " << y << " channel " << k;
        }
      }
    }
    // d = 8: cell 1 (45 degrees left) <-> cell 7 (45 degrees right); ahead and behind stay.
    EXPECT_FLOAT_EQ(cells[1], 0.7f);
    EXPECT_FLOAT_EQ(cells[7], 0.1f);
    EXPECT_FLOAT_EQ(cells[0], 0.0f);
    EXPECT_FLOAT_EQ(cells[4], 0.4f);
    EXPECT_FLOAT_EQ(cells[2], 0.6f);
    EXPECT_FLOAT_EQ(cells[3], 0.5f);

    // Twice is the identity.
    Image back(in.size());
    std::vector<float> cells_back(8);
    augment(c, rng, w, h, out, back, cells, cells_back, true);
    EXPECT_EQ(back, in);
    EXPECT_EQ(cells_back, kCells8);
  }
}

TEST(Augment, MirrorCellsForEachBoundaryCount) {
  for (const int d : {8, 12, 24}) {
    std::vector<float> in(static_cast<std::size_t>(d));
    for (int t = 0; t < d; ++t) in[static_cast<std::size_t>(t)] = static_cast<float>(t);
    std::vector<float> out(in.size());
    mirror_cells(in, out);
    for (int t = 0; t < d; ++t) {
      EXPECT_EQ(out[static_cast<std::size_t>(t)], static_cast<float>((d - t) % d)) << d << " " << t;
    }
    std::vector<float> in_place = in;
    mirror_cells(in_place, in_place);
    EXPECT_EQ(in_place, out);
  }
  std::vector<float> three{1, 2, 3}, two(2);
  EXPECT_THROW(mirror_cells(three, two), std::invalid_argument);
  EXPECT_THROW(mirror_cells(std::span<const float>(three).subspan(0, 2),
                            std::span<float>(three).subspan(1, 2)),
               std::invalid_argument);
}

TEST(Augment, NoFlipWhenCellsCannotBeMirrored) {
  AugmentConfig c = none();
  c.flip = 1.0f;
  const Image in = pattern(8, 4);
  Image out(in.size());
  std::vector<float> cells(8);
  nn::Rng rng(3);
  augment(c, rng, 8, 4, in, out, kCells8, cells, false);
  EXPECT_EQ(out, in);
  EXPECT_EQ(cells, kCells8);
}

TEST(Augment, NoneLeavesImagesUnchanged) {
  const AugmentConfig c = none();
  EXPECT_FALSE(c.any());
  const Image in = pattern(16, 16);
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Image out(in.size(), 0);
    std::vector<float> cells(8, -1.0f);
    nn::Rng rng(seed);
    augment(c, rng, 16, 16, in, out, kCells8, cells, true);
    EXPECT_EQ(out, in);
    EXPECT_EQ(cells, kCells8);
  }
}

TEST(Augment, BrightnessShiftsTheMean) {
  const Image in = pattern(16, 16);
  AugmentParams up;
  up.brightness = 0.1f;
  AugmentParams down;
  down.brightness = -0.1f;
  EXPECT_NEAR(mean(apply(up, in, 16, 16)) - mean(in), 25.5, 0.6);
  EXPECT_NEAR(mean(apply(down, in, 16, 16)) - mean(in), -25.5, 0.6);

  // Drawn: an offset within [-b, b], of both signs over seeds.
  AugmentConfig c = none();
  c.brightness = 0.2f;
  int raised = 0, lowered = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    Image out(in.size());
    std::vector<float> cells(8);
    nn::Rng rng(seed);
    augment(c, rng, 16, 16, in, out, kCells8, cells, true);
    const double shift = mean(out) - mean(in);
    EXPECT_LE(std::abs(shift), 0.2 * 255 + 0.6) << seed;
    if (shift > 1.0) ++raised;
    if (shift < -1.0) ++lowered;
  }
  EXPECT_GT(raised, 5);
  EXPECT_GT(lowered, 5);
}

TEST(Augment, ContrastScalesAroundTheMean) {
  const Image in = pattern(16, 16);
  AugmentParams more;
  more.contrast = 1.3f;
  AugmentParams less;
  less.contrast = 0.5f;
  const Image high = apply(more, in, 16, 16);
  const Image low = apply(less, in, 16, 16);
  EXPECT_NEAR(luminance_sd(high) / luminance_sd(in), 1.3, 0.05);
  EXPECT_NEAR(luminance_sd(low) / luminance_sd(in), 0.5, 0.05);
  EXPECT_NEAR(mean(high), mean(in), 2.0);
  EXPECT_NEAR(mean(low), mean(in), 2.0);
}

TEST(Augment, GammaAboveOneDarkensMidTones) {
  const Image in = flat(4, 4, 128, 0, 255);
  AugmentParams dark;
  dark.gamma = 2.0f;
  AugmentParams light;
  light.gamma = 0.5f;
  const Image d = apply(dark, in, 4, 4);
  const Image l = apply(light, in, 4, 4);
  EXPECT_EQ(d[0], 64);   // 255 * (128/255)^2 = 64.25
  EXPECT_EQ(l[0], 181);  // 255 * sqrt(128/255) = 180.7
  EXPECT_EQ(d[1], 0);
  EXPECT_EQ(d[2], 255);
  EXPECT_EQ(l[1], 0);
  EXPECT_EQ(l[2], 255);
}

TEST(Augment, SaturationZeroIsGrayAndAboveOneSpreadsChannels) {
  const Image in = pattern(16, 16);
  AugmentParams gray;
  gray.saturation = 0.0f;
  const Image g = apply(gray, in, 16, 16);
  for (std::size_t i = 0; i < g.size(); i += 3) {
    ASSERT_EQ(g[i], g[i + 1]) << i;
    ASSERT_EQ(g[i], g[i + 2]) << i;
  }
  AugmentParams vivid;
  vivid.saturation = 1.5f;
  EXPECT_GT(mean_spread(apply(vivid, in, 16, 16)), 1.2 * mean_spread(in));
  AugmentParams dull;
  dull.saturation = 0.5f;
  EXPECT_LT(mean_spread(apply(dull, in, 16, 16)), 0.8 * mean_spread(in));
}

TEST(Augment, HueRotatesAboutTheGrayAxis) {
  AugmentParams third;
  third.hue = 2.0f * std::numbers::pi_v<float> / 3.0f;  // R -> G -> B -> R
  const Image red = flat(2, 2, 200, 0, 0);
  const Image turned = apply(third, red, 2, 2);
  EXPECT_NEAR(turned[0], 0, 1);
  EXPECT_NEAR(turned[1], 200, 1);
  EXPECT_NEAR(turned[2], 0, 1);

  AugmentParams small;
  small.hue = 0.3f;  // red turns towards green, not blue
  const Image warm = apply(small, red, 2, 2);
  EXPECT_LT(warm[0], 200);
  EXPECT_GT(warm[1], warm[2]);

  // Grays stay.
  const Image gray = flat(2, 2, 90, 90, 90);
  const Image g = apply(small, gray, 2, 2);
  for (const auto v : g) EXPECT_NEAR(v, 90, 1);
}

TEST(Augment, GrayscaleMakesChannelsEqualToLuminance) {
  AugmentConfig c = none();
  c.grayscale = 1.0f;
  const Image in = pattern(16, 16);
  Image out(in.size());
  std::vector<float> cells(8);
  nn::Rng rng(5);
  augment(c, rng, 16, 16, in, out, kCells8, cells, true);
  for (std::size_t i = 0; i < out.size(); i += 3) {
    ASSERT_EQ(out[i], out[i + 1]);
    ASSERT_EQ(out[i], out[i + 2]);
    const double y = 0.299 * in[i] + 0.587 * in[i + 1] + 0.114 * in[i + 2];
    ASSERT_NEAR(out[i], y, 0.51) << i;
  }
}

TEST(Augment, ChannelShufflePermutesEachPixelsValues) {
  AugmentConfig c = none();
  c.channel_shuffle = 1.0f;
  const Image in = pattern(16, 16);
  std::set<std::array<std::uint8_t, 3>> first_pixels;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    Image out(in.size());
    std::vector<float> cells(8);
    nn::Rng rng(seed);
    augment(c, rng, 16, 16, in, out, kCells8, cells, true);
    EXPECT_NE(out, in) << "a shuffle is never the identity";
    for (std::size_t i = 0; i < out.size(); i += 3) {
      std::array<std::uint8_t, 3> a{in[i], in[i + 1], in[i + 2]};
      std::array<std::uint8_t, 3> b{out[i], out[i + 1], out[i + 2]};
      std::sort(a.begin(), a.end());
      std::sort(b.begin(), b.end());
      ASSERT_EQ(a, b) << "pixel " << i / 3 << " seed " << seed;
    }
    first_pixels.insert({out[0], out[1], out[2]});
  }
  EXPECT_EQ(first_pixels.size(), 5u) << "all five non-identity permutations occur";
}

TEST(Augment, NoiseHasTheAskedStandardDeviation) {
  AugmentConfig c = none();
  c.noise = 0.05f;  // 12.75 levels
  const Image in = flat(64, 64, 128, 128, 128);
  Image out(in.size());
  std::vector<float> cells(8);
  nn::Rng rng(11);
  augment(c, rng, 64, 64, in, out, kCells8, cells, true);
  double sum = 0.0, sum2 = 0.0;
  int within_one_sd = 0;
  for (const auto v : out) {
    const double e = v - 128.0;
    sum += e;
    sum2 += e * e;
    if (std::abs(e) <= 12.75) ++within_one_sd;
  }
  const double n = static_cast<double>(out.size());
  EXPECT_NEAR(sum / n, 0.0, 0.5);
  EXPECT_NEAR(std::sqrt(sum2 / n), 12.75, 0.5);
  // Bell-shaped: about 68 % within one standard deviation (a uniform would give 58 %).
  EXPECT_NEAR(within_one_sd / n, 0.68, 0.03);
}

TEST(Augment, SameSeedSameBytesOtherSeedOtherBytes) {
  AugmentConfig c = default_augment();
  c.channel_shuffle = 0.3f;
  const Image in = pattern(32, 24);
  const auto run = [&](std::uint64_t seed) {
    Image out(in.size());
    std::vector<float> cells(8);
    nn::Rng rng(seed);
    for (int i = 0; i < 3; ++i) augment(c, rng, 32, 24, in, out, kCells8, cells, true);
    return out;
  };
  EXPECT_EQ(run(42), run(42));
  EXPECT_NE(run(42), run(43));
}

TEST(Augment, InPlaceEqualsOutOfPlace) {
  AugmentConfig c = default_augment();
  c.flip = 1.0f;
  c.channel_shuffle = 0.5f;
  for (const int w : {7, 8}) {
    const Image in = pattern(w, 5);
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      Image out(in.size());
      std::vector<float> cells(8);
      nn::Rng a(seed);
      augment(c, a, w, 5, in, out, kCells8, cells, true);
      Image same = in;
      std::vector<float> same_cells = kCells8;
      nn::Rng b(seed);
      augment(c, b, w, 5, same, same, same_cells, same_cells, true);
      EXPECT_EQ(same, out) << "w " << w << " seed " << seed;
      EXPECT_EQ(same_cells, cells);
    }
  }
}

TEST(Augment, BadSizesAndConfigsThrow) {
  const AugmentConfig c = default_augment();
  Image in = pattern(4, 4);
  Image out(in.size());
  Image small(in.size() - 1);
  std::vector<float> cells(8), few(7);
  nn::Rng rng(1);
  EXPECT_THROW(augment(c, rng, 4, 4, small, out, kCells8, cells, true), std::invalid_argument);
  EXPECT_THROW(augment(c, rng, 4, 4, in, small, kCells8, cells, true), std::invalid_argument);
  EXPECT_THROW(augment(c, rng, 0, 4, in, out, kCells8, cells, true), std::invalid_argument);
  EXPECT_THROW(augment(c, rng, 4, 4, in, out, kCells8, few, true), std::invalid_argument);
  EXPECT_THROW(augment(c, rng, 2, 4, std::span<const std::uint8_t>(in).subspan(0, 24),
                       std::span<std::uint8_t>(in).subspan(3, 24), kCells8, cells, true),
               std::invalid_argument);
  AugmentConfig bad = c;
  bad.flip = 2.0f;
  try {
    augment(bad, rng, 4, 4, in, out, kCells8, cells, true);
    FAIL() << "flip 2 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("flip=2"), std::string::npos) << e.what();
  }
  bad = c;
  bad.noise = std::nanf("");
  EXPECT_TRUE(validate(bad).has_value());
  EXPECT_FALSE(validate(c).has_value());
}

TEST(AugmentText, ParsesKeysAndPresets) {
  AugmentConfig c;
  ASSERT_FALSE(parse_augment("brightness=0.2, contrast=0.3", c).has_value());
  EXPECT_FLOAT_EQ(c.flip, 0.5f);  // from AugmentConfig{}
  EXPECT_FLOAT_EQ(c.brightness, 0.2f);
  EXPECT_FLOAT_EQ(c.contrast, 0.3f);
  EXPECT_FLOAT_EQ(c.noise, 0.0f);

  ASSERT_FALSE(parse_augment("none", c).has_value());
  EXPECT_FALSE(c.any());
  ASSERT_FALSE(parse_augment("none,noise=0.01", c).has_value());
  EXPECT_TRUE(c.any());
  EXPECT_FLOAT_EQ(c.flip, 0.0f);
  EXPECT_FLOAT_EQ(c.noise, 0.01f);

  ASSERT_FALSE(parse_augment("default,noise=0", c).has_value());
  EXPECT_FLOAT_EQ(c.noise, 0.0f);
  EXPECT_FLOAT_EQ(c.brightness, default_augment().brightness);

  ASSERT_FALSE(parse_augment("flip=1,brightness=1,contrast=1,gamma=3,saturation=1,hue=1,"
                             "channel_shuffle=1,grayscale=1,noise=0.25",
                             c)
                   .has_value());
  EXPECT_FLOAT_EQ(c.gamma, 3.0f);
  EXPECT_FLOAT_EQ(c.channel_shuffle, 1.0f);
  EXPECT_FLOAT_EQ(c.grayscale, 1.0f);
  EXPECT_FLOAT_EQ(c.hue, 1.0f);
  EXPECT_FLOAT_EQ(c.saturation, 1.0f);
  EXPECT_FLOAT_EQ(c.noise, 0.25f);
}

TEST(AugmentText, ErrorsNameTheItemAndLeaveTheConfig) {
  const AugmentConfig before = default_augment();
  const auto expect_error = [&](const char* text, const char* names) {
    AugmentConfig c = before;
    const auto e = parse_augment(text, c);
    ASSERT_TRUE(e.has_value()) << text;
    EXPECT_NE(e->find(names), std::string::npos) << text << " -> " << *e;
    EXPECT_EQ(describe(c), describe(before)) << text;
  };
  expect_error("flip=0.5,brightnes=0.2", "unknown key \"brightnes\"");
  expect_error("flip=abc", "flip=abc is not a number");
  expect_error("flip=0.5x", "flip=0.5x is not a number");
  expect_error("noise=inf", "noise=inf is not a number");
  expect_error("flip=", "flip= is not a number");
  expect_error("flip=1.5", "flip=1.5 is out of range [0, 1]");
  expect_error("gamma=-0.1", "gamma=-0.1 is out of range [0, 3]");
  expect_error("noise=0.3", "noise=0.3 is out of range [0, 0.25]");
  expect_error("contrast", "\"contrast\" has no value");
  expect_error("hue=0.1,hue=0.2", "\"hue\" is given twice");
  expect_error("", "empty");
  expect_error("flip=0.5,,noise=0.1", "empty item");
}

TEST(AugmentText, DescribeRoundTrips) {
  EXPECT_EQ(describe(none()), "none");
  AugmentConfig c = none();
  c.brightness = 0.2f;
  EXPECT_EQ(describe(c), "flip=0,brightness=0.2");
  EXPECT_EQ(describe(AugmentConfig{}), "flip=0.5");
  for (const AugmentConfig& original : {c, default_augment(), AugmentConfig{}, none()}) {
    AugmentConfig back;
    ASSERT_FALSE(parse_augment(describe(original), back).has_value()) << describe(original);
    EXPECT_EQ(describe(back), describe(original));
    EXPECT_EQ(back.flip, original.flip);
    EXPECT_EQ(back.noise, original.noise);
    EXPECT_EQ(back.brightness, original.brightness);
  }
}

}  // namespace
}  // namespace bcnav::fw::learn
