// Textures: procedural tiles are deterministic, seeded and patterned; sampling is bilinear and
// wraps around; image textures read RGB.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim_backend/world/texture.hpp"

namespace bcnav::sim {
namespace {

TextureSpec spec_for(TextureKind kind, std::uint32_t seed = 7) {
  TextureSpec s;
  s.name = std::string("t_") + to_string(kind);
  s.kind = kind;
  s.seed = seed;
  s.tile_m = 1.0;
  switch (kind) {
    case TextureKind::kSolid:
      s.colors = {{120, 80, 40}};
      break;
    case TextureKind::kPlaster:
    case TextureKind::kPlanks:
      s.colors = {{180, 140, 100}};
      break;
    case TextureKind::kStripes:
      s.colors = {{200, 30, 30}, {30, 200, 30}, {30, 30, 200}};
      break;
    default:
      s.colors = {{180, 60, 40}, {220, 220, 210}};
      break;
  }
  return s;
}

const std::vector<TextureKind> kProcedural = {
    TextureKind::kSolid, TextureKind::kBricks,  TextureKind::kPlaster,  TextureKind::kPlanks,
    TextureKind::kTiles, TextureKind::kStripes, TextureKind::kCheckers, TextureKind::kNoise};

bool same_bytes(const cv::Mat3b& a, const cv::Mat3b& b) {
  return a.size() == b.size() && a.isContinuous() && b.isContinuous() &&
         std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

// FNV-1a over the tile bytes.
std::uint64_t fnv1a(const cv::Mat3b& m) {
  std::uint64_t h = 14695981039346656037ULL;
  for (std::size_t i = 0; i < m.total() * m.elemSize(); ++i) {
    h ^= m.data[i];
    h *= 1099511628211ULL;
  }
  return h;
}

TEST(WorldTextures, KindNamesRoundTrip) {
  for (int k = 0; k <= static_cast<int>(TextureKind::kImage); ++k) {
    const auto kind = static_cast<TextureKind>(k);
    TextureKind back = TextureKind::kSolid;
    ASSERT_TRUE(texture_kind_from_string(to_string(kind), back)) << to_string(kind);
    EXPECT_EQ(back, kind);
  }
  TextureKind unused = TextureKind::kSolid;
  EXPECT_FALSE(texture_kind_from_string("brick", unused));
}

TEST(WorldTextures, ProceduralTilesAreDeterministic) {
  for (const TextureKind kind : kProcedural) {
    const Texture a = make_texture(spec_for(kind));
    const Texture b = make_texture(spec_for(kind));
    EXPECT_EQ(a.tile().size(), cv::Size(kProceduralTilePx, kProceduralTilePx)) << to_string(kind);
    EXPECT_TRUE(same_bytes(a.tile(), b.tile())) << to_string(kind);
  }
}

TEST(WorldTextures, SeedChangesEveryPatternedKind) {
  for (const TextureKind kind : kProcedural) {
    if (kind == TextureKind::kSolid) continue;
    const Texture a = make_texture(spec_for(kind, 1));
    const Texture b = make_texture(spec_for(kind, 2));
    EXPECT_FALSE(same_bytes(a.tile(), b.tile())) << to_string(kind);
  }
}

TEST(WorldTextures, PatternedKindsAreNotUniformAndSolidIs) {
  for (const TextureKind kind : kProcedural) {
    const Texture t = make_texture(spec_for(kind));
    cv::Scalar mean, stddev;
    cv::meanStdDev(t.tile(), mean, stddev);
    const double sd = stddev[0] + stddev[1] + stddev[2];
    if (kind == TextureKind::kSolid) {
      EXPECT_EQ(sd, 0.0);
      EXPECT_EQ(t.tile()(10, 20), cv::Vec3b(120, 80, 40));
    } else {
      EXPECT_GT(sd, 3.0) << to_string(kind) << " looks uniform";
    }
  }
}

TEST(WorldTextures, TilesRepeatWithoutASeam) {
  // The colour step across the tile's edge is like the step between two neighbouring columns
  // or rows inside it, so the repeat does not show.
  for (const TextureKind kind :
       {TextureKind::kPlaster, TextureKind::kNoise, TextureKind::kPlanks}) {
    const Texture texture = make_texture(spec_for(kind));
    const cv::Mat3b& m = texture.tile();
    const int n = m.cols;
    const auto step = [&](int c0, int c1, bool columns) {
      double sum = 0.0;
      for (int i = 0; i < n; ++i) {
        const cv::Vec3b a = columns ? m(i, c0) : m(c0, i);
        const cv::Vec3b b = columns ? m(i, c1) : m(c1, i);
        for (int k = 0; k < 3; ++k) sum += std::abs(int(a[k]) - int(b[k]));
      }
      return sum / n;
    };
    for (const bool columns : {true, false}) {
      double inside = 0.0;
      for (int c = 0; c + 1 < n; ++c) inside += step(c, c + 1, columns);
      inside /= (n - 1);
      EXPECT_LT(step(n - 1, 0, columns), 3.0 * inside + 4.0)
          << to_string(kind) << (columns ? " left/right" : " top/bottom");
    }
  }
}

TEST(WorldTextures, KnownTileHashes) {
  // The generators use only an integer hash and exact arithmetic, so these hold on every
  // platform. Change them only together with a deliberate change of a generator.
  EXPECT_EQ(fnv1a(make_texture(spec_for(TextureKind::kBricks, 3)).tile()), 12508670812722450719ULL);
  EXPECT_EQ(fnv1a(make_texture(spec_for(TextureKind::kNoise, 3)).tile()), 11139140899864683386ULL);
}

TEST(WorldTextures, MeanIsTheTileMean) {
  cv::Mat3b tile(2, 2, cv::Vec3b(0, 0, 0));
  tile(0, 0) = cv::Vec3b(200, 100, 40);
  const Texture t(TextureSpec{}, tile);
  EXPECT_FLOAT_EQ(t.mean()[0], 50.f);
  EXPECT_FLOAT_EQ(t.mean()[1], 25.f);
  EXPECT_FLOAT_EQ(t.mean()[2], 10.f);
}

TEST(WorldTextures, SampleHitsTexelCentresAndInterpolates) {
  // A 2 by 2 tile over 1 m: texel centres at u = 0.25, 0.75 and v = 0.75 (row 0), 0.25 (row 1).
  cv::Mat3b tile(2, 2);
  tile(0, 0) = {0, 0, 0};
  tile(0, 1) = {100, 0, 0};
  tile(1, 0) = {0, 100, 0};
  tile(1, 1) = {0, 0, 100};
  TextureSpec spec;
  spec.tile_m = 1.0;
  const Texture t(spec, tile);
  EXPECT_EQ(t.sample(0.25, 0.75), cv::Vec3f(0, 0, 0));
  EXPECT_EQ(t.sample(0.75, 0.75), cv::Vec3f(100, 0, 0));
  EXPECT_EQ(t.sample(0.25, 0.25), cv::Vec3f(0, 100, 0));
  EXPECT_EQ(t.sample(0.75, 0.25), cv::Vec3f(0, 0, 100));
  const cv::Vec3f mid = t.sample(0.5, 0.75);  // halfway along the top row
  EXPECT_NEAR(mid[0], 50.f, 1e-4);
  const cv::Vec3f centre = t.sample(0.5, 0.5);
  EXPECT_NEAR(centre[0], 25.f, 1e-4);
  EXPECT_NEAR(centre[1], 25.f, 1e-4);
  EXPECT_NEAR(centre[2], 25.f, 1e-4);
  // Across the tile's edge the sample blends the last texel with the first one.
  const cv::Vec3f edge = t.sample(0.0, 0.75);
  EXPECT_NEAR(edge[0], 50.f, 1e-4);
}

TEST(WorldTextures, SampleWraps) {
  TextureSpec spec = spec_for(TextureKind::kBricks);
  spec.tile_m = 0.8;
  const Texture t = make_texture(spec);
  for (const double u : {0.013, 0.31, 0.77}) {
    for (const double v : {0.002, 0.45, 0.79}) {
      const cv::Vec3f ref = t.sample(u, v);
      for (const int k : {-3, -1, 1, 2, 50}) {
        const cv::Vec3f a = t.sample(u + k * 0.8, v);
        const cv::Vec3f b = t.sample(u, v + k * 0.8);
        for (int c = 0; c < 3; ++c) {
          EXPECT_NEAR(a[c], ref[c], 0.05) << "u " << u << " v " << v << " k " << k;
          EXPECT_NEAR(b[c], ref[c], 0.05) << "u " << u << " v " << v << " k " << k;
        }
      }
    }
  }
}

TEST(WorldTextures, ImageKeepsItsAspectRatioAlongV) {
  cv::Mat3b tile(1, 4, cv::Vec3b(0, 0, 0));  // 4 wide, 1 high: tile 2 m along u, 0.5 m along v
  tile(0, 1) = {255, 255, 255};
  TextureSpec spec;
  spec.kind = TextureKind::kImage;
  spec.tile_m = 2.0;
  const Texture t(spec, tile);
  EXPECT_EQ(t.sample(0.75, 0.25), cv::Vec3f(255, 255, 255));
  EXPECT_EQ(t.sample(0.75, 0.75), cv::Vec3f(255, 255, 255));  // v repeats every 0.5 m
}

TEST(WorldTextures, BadSpecsThrowNamingTheTexture) {
  TextureSpec missing;
  missing.name = "poster";
  missing.kind = TextureKind::kImage;
  missing.image_path = "no/such/poster.png";
  try {
    (void)make_texture(missing);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("poster"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("no/such/poster.png"), std::string::npos);
  }
  TextureSpec few = spec_for(TextureKind::kCheckers);
  few.colors.resize(1);
  EXPECT_THROW((void)make_texture(few), std::runtime_error);
  TextureSpec zero = spec_for(TextureKind::kNoise);
  zero.tile_m = 0.0;
  EXPECT_THROW((void)make_texture(zero), std::runtime_error);
}

}  // namespace
}  // namespace bcnav::sim
