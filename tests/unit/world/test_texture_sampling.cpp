// Texture sampling (world/texture_sampling.hpp) is one rule: Texture::sample is the camera's tap
// at full resolution, a wall column's shortcut is the general trilinear tap, the tile lies on
// the surface as its spec says, and the mip pyramid halves down to one texel.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <opencv2/core.hpp>
#include <utility>
#include <vector>

#include "sim_backend/world/texture.hpp"
#include "sim_backend/world/texture_sampling.hpp"

namespace bcnav::sim {
namespace {

Texture bricks(double tile_m) {
  TextureSpec s;
  s.name = "bricks";
  s.kind = TextureKind::kBricks;
  s.colors = {{180, 60, 40}, {220, 220, 210}};
  s.tile_m = tile_m;
  s.seed = 5;
  return make_texture(s);
}

// An image-like tile of odd, unequal sides with pseudo-random texels.
Texture odd_image(int cols, int rows, double tile_m) {
  cv::Mat3b tile(rows, cols);
  std::uint32_t state = 99;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      for (int k = 0; k < 3; ++k) {
        state = state * 1664525u + 1013904223u;
        tile(r, c)[k] = static_cast<std::uint8_t>(state >> 24);
      }
    }
  }
  TextureSpec s;
  s.name = "image";
  s.kind = TextureKind::kImage;
  s.tile_m = tile_m;
  return Texture(s, tile);
}

// Surface coordinates over a few tiles on both sides of zero.
std::vector<double> coordinates() {
  std::vector<double> out;
  for (int i = -60; i <= 60; ++i) {
    out.push_back(i * 0.0537 + 0.0011);
  }
  return out;
}

TEST(TextureSampling, TextureSampleIsTheCameraTapAtFullResolution) {
  for (const Texture& t : {bricks(0.8), odd_image(37, 23, 0.6)}) {
    const MipChain chain = make_mip_chain(t);
    for (const double u : coordinates()) {
      for (const double v : coordinates()) {
        float tap[3];
        sample_mips(chain, u, v, 0.f, tap);  // a footprint under one texel: level 0 alone
        const cv::Vec3f s = t.sample(u, v);
        ASSERT_EQ(s, cv::Vec3f(tap[0], tap[1], tap[2])) << t.spec().name << " " << u << " " << v;
      }
    }
  }
}

TEST(TextureSampling, ColumnSamplerIsTheTrilinearTap) {
  for (const Texture& t : {bricks(0.8), odd_image(37, 23, 0.6)}) {
    const MipChain chain = make_mip_chain(t);
    // Footprints from under a texel to beyond the whole tile: every level, blended or not.
    for (float footprint = 1e-4f; footprint < 4.f; footprint *= 1.37f) {
      for (const double u : {-1.3, 0.0, 0.2999, 2.75}) {
        const MipColumnSampler column(chain, u, footprint);
        for (const double v : coordinates()) {
          float general[3];
          float shortcut[3];
          sample_mips(chain, u, v, footprint, general);
          column.sample(v, shortcut);
          for (int k = 0; k < 3; ++k) {
            ASSERT_EQ(shortcut[k], general[k]) << footprint << " " << u << " " << v;
          }
        }
      }
    }
  }
}

TEST(TextureSampling, TileLiesOnTheSurfaceAsItsSpecSays) {
  TextureSpec spec;
  spec.tile_m = 2.0;
  const TilePlacement wide = place_tile(spec, 4, 1);  // square texels: 0.5 m high
  EXPECT_DOUBLE_EQ(wide.tile_u_m, 2.0);
  EXPECT_DOUBLE_EQ(wide.tile_v_m, 0.5);
  EXPECT_DOUBLE_EQ(wide.per_u_m, 0.5);
  EXPECT_DOUBLE_EQ(wide.per_v_m, 2.0);
  spec.tile_m = 0.0;  // not a size: 1 m
  EXPECT_DOUBLE_EQ(place_tile(spec, 8, 8).tile_u_m, 1.0);

  // Fractions from the tile's left edge along u and from its top edge (v falls) along v.
  EXPECT_FLOAT_EQ(tile_fraction_u(wide, 0.5), 0.25f);
  EXPECT_FLOAT_EQ(tile_fraction_u(wide, -0.5), 0.75f);
  EXPECT_FLOAT_EQ(tile_fraction_v(wide, 0.125), 0.75f);
  EXPECT_FLOAT_EQ(tile_fraction_v(wide, -0.125), 0.25f);
}

TEST(TextureSampling, MipChainHalvesDownToOneTexel) {
  const Texture t = odd_image(50, 31, 1.0);
  const MipChain chain = make_mip_chain(t);
  const std::vector<std::pair<int, int>> sizes = {{50, 31}, {25, 15}, {12, 7},
                                                  {6, 3},   {3, 1},   {1, 1}};
  ASSERT_EQ(chain.levels.size(), sizes.size());
  for (std::size_t l = 0; l < sizes.size(); ++l) {
    EXPECT_EQ(chain.levels[l].w, sizes[l].first) << l;
    EXPECT_EQ(chain.levels[l].h, sizes[l].second) << l;
    EXPECT_EQ(chain.levels[l].texels.size(),
              static_cast<std::size_t>(sizes[l].first) * static_cast<std::size_t>(sizes[l].second));
  }
  EXPECT_FLOAT_EQ(chain.texels_per_m, 50.f);
  // Level 0 is the tile's bytes, packed 0x00BBGGRR.
  const cv::Vec3b& p = t.tile()(3, 7);
  EXPECT_EQ(chain.levels[0].texels[3 * 50 + 7],
            std::uint32_t{p[0]} | (std::uint32_t{p[1]} << 8) | (std::uint32_t{p[2]} << 16));

  // A texture without a tile is its mean colour, one texel.
  const MipChain none = make_mip_chain(Texture());
  ASSERT_EQ(none.levels.size(), 1u);
  EXPECT_EQ(none.levels[0].texels, std::vector<std::uint32_t>{0u});
}

TEST(TextureSampling, FootprintPicksTheLevel) {
  int l0 = -1;
  float f = -1.f;
  mip_level_of_detail(0.5f, 8, l0, f);  // under a texel per pixel: full resolution
  EXPECT_EQ(l0, 0);
  EXPECT_EQ(f, 0.f);
  mip_level_of_detail(4.f, 8, l0, f);  // 4 texels per pixel: the quarter-size level
  EXPECT_EQ(l0, 2);
  EXPECT_EQ(f, 0.f);
  mip_level_of_detail(6.f, 8, l0, f);  // between levels 2 and 3
  EXPECT_EQ(l0, 2);
  EXPECT_GT(f, 0.f);
  EXPECT_LT(f, 1.f);
  mip_level_of_detail(1e6f, 8, l0, f);  // beyond the pyramid: its last level alone
  EXPECT_EQ(l0, 8);
  EXPECT_EQ(f, 0.f);
}

TEST(TextureSampling, NonFiniteCoordinatesGiveTheMean) {
  const Texture t = bricks(1.0);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(t.sample(inf, 0.3), t.mean());
  EXPECT_EQ(t.sample(0.3, std::numeric_limits<double>::quiet_NaN()), t.mean());
  // Far out, where every double is a whole number of tiles, the tile's left (top) edge.
  EXPECT_EQ(t.sample(0x1p60, 0.3), t.sample(0.0, 0.3));
}

}  // namespace
}  // namespace bcnav::sim
