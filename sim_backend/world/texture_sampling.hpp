// How a texture is sampled: the one rule for everything that looks at one (Texture::sample,
// the camera), so a texture shows the same colours wherever it is seen.
//
// Surface coordinates are metres, u along the surface and v upwards. The tile repeats every
// tile_m along u and, with square texels, every tile_m * rows / cols along v; its row 0 is the
// top (+v) edge and texel centres sit at half-integer positions. A tile has a mip pyramid
// (each level a box-filtered half of the one before); a tap is bilinear within a level, in
// 8-bit fixed point, and trilinear across two levels picked by the footprint of the pixel.
//
// The taps are inline: the camera takes them for every pixel, in its hot loop.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim_backend/world/texture.hpp"

namespace bcnav::sim {

// Where a tile lies on a surface.
struct TilePlacement {
  double tile_u_m = 1.0;  // one repeat along u: the spec's tile_m
  double tile_v_m = 1.0;  // one repeat along v: tile_u_m * rows / cols
  double per_u_m = 1.0;   // repeats per metre: 1 / tile_u_m
  double per_v_m = 1.0;   // 1 / tile_v_m
};

// The placement of a tile of cols x rows texels of a texture with this spec (a tile_m that is
// not positive counts as 1 m).
TilePlacement place_tile(const TextureSpec& spec, int cols, int rows);

// One level of a mip pyramid: RGB packed as 0x00BBGGRR, row-major, row 0 at the top of the
// tile (its +v edge).
struct MipLevel {
  int w = 0;
  int h = 0;
  float fw = 0.f;  // w and h as floats
  float fh = 0.f;
  std::vector<std::uint32_t> texels;
};

struct MipChain {
  std::vector<MipLevel> levels;  // levels[0] is the tile itself, each next one half the size
  TilePlacement placement;
  float texels_per_m = 1.f;  // level 0, along u
};

// The pyramid of a texture's tile, down to 1 x 1; a texture without a tile gets its mean colour
// as a 1 x 1 tile.
MipChain make_mip_chain(const Texture& texture);

// The bilinear tap of level 0 at the surface point (u_m, v_m), from the 8-bit RGB tile itself
// (what Texture::sample returns): the same arithmetic as a tap into the tile's mip chain. False,
// leaving `out` alone, for an empty tile or where u_m or v_m is not finite.
bool sample_tile(const cv::Mat3b& tile, const TilePlacement& placement, double u_m, double v_m,
                 float* out);

// ---------------------------------------------------------------------------------------------
// Position on the tile
// ---------------------------------------------------------------------------------------------

namespace detail {

// The fractional part of x in [0, 1); 0 where |x| >= 2^52 (from there on every double is a
// whole number) and where x is not finite, so that no coordinate, however far, can index
// outside a tile.
inline double fract(double x) {
  if (!(std::abs(x) < 0x1p52)) {
    return 0.0;
  }
  const double t = static_cast<double>(static_cast<long long>(x));
  const double f = x - t;
  return f < 0.0 ? f + 1.0 : f;
}

// floor(x) for x >= -1 without a library call.
inline int floor_from_minus1(float x) {
  return static_cast<int>(x + 1.f) - 1;
}

// log2(x) for x >= 1, piecewise linear between powers of two (error < 0.09): plenty for a
// level of detail, and monotonic and continuous.
inline float fast_log2(float x) {
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(x);
  const int e = static_cast<int>(bits >> 23) - 127;
  const float m = std::bit_cast<float>((bits & 0x007fffffu) | 0x3f800000u);  // in [1, 2)
  return static_cast<float>(e) + (m - 1.f);
}

}  // namespace detail

// Where surface coordinate u_m (v_m) falls along the tile's width (height), as a fraction in
// [0, 1) from its left (top) edge (0 beyond 2^52 tile lengths, and where it is not finite).
inline float tile_fraction_u(const TilePlacement& p, double u_m) {
  return static_cast<float>(detail::fract(u_m * p.per_u_m));
}
inline float tile_fraction_v(const TilePlacement& p, double v_m) {
  return static_cast<float>(detail::fract(-v_m * p.per_v_m));  // v grows upwards, rows down
}

// ---------------------------------------------------------------------------------------------
// Bilinear taps within one level
// ---------------------------------------------------------------------------------------------

// One axis of a bilinear tap into a tile of n texels that wraps around: the two texel indices
// and their weights in 8-bit fixed point (summing to 256).
struct BilinearAxis {
  int i0;
  int i1;
  std::uint32_t w0;
  std::uint32_t w1;
};

// The axis at the fraction f in [0, 1] of a tile of n texels (nf: n as a float).
inline BilinearAxis bilinear_axis(float f, float nf, int n) {
  const float x = f * nf - 0.5f;  // texel centres at half-integers; x in [-0.5, n - 0.5]
  int i0 = detail::floor_from_minus1(x);
  const std::uint32_t w1 =
      std::min(static_cast<std::uint32_t>((x - static_cast<float>(i0)) * 256.f), 256u);
  if (i0 < 0) {
    i0 += n;
  }
  if (i0 >= n) {
    i0 -= n;
  }
  return {i0, i0 + 1 == n ? 0 : i0 + 1, 256u - w1, w1};
}

// A blend of texels in 8-bit units times 256: R and B share one 32-bit multiply per texel
// (each 16-bit lane stays below 65536).
struct TexelBlend {
  std::uint32_t rb;  // R in bits 0..15, B in bits 16..31
  std::uint32_t g;

  // As RGB floats in 8-bit units.
  void store(float* out) const {
    constexpr float k = 1.f / 256.f;
    out[0] = static_cast<float>(rb & 0xffffu) * k;
    out[1] = static_cast<float>(g) * k;
    out[2] = static_cast<float>(rb >> 16) * k;
  }
};

// The bilinear blend of four packed texels: p01 is p00's neighbour along the row, p10 along the
// column.
inline TexelBlend blend_texels(std::uint32_t p00, std::uint32_t p01, std::uint32_t p10,
                               std::uint32_t p11, const BilinearAxis& ax, const BilinearAxis& ay) {
  const std::uint32_t w00 = (ax.w0 * ay.w0) >> 8;
  const std::uint32_t w01 = (ax.w1 * ay.w0) >> 8;
  const std::uint32_t w10 = (ax.w0 * ay.w1) >> 8;
  const std::uint32_t w11 = 256u - w00 - w01 - w10;
  constexpr std::uint32_t kRB = 0x00ff00ffu;
  return {(p00 & kRB) * w00 + (p01 & kRB) * w01 + (p10 & kRB) * w10 + (p11 & kRB) * w11,
          ((p00 >> 8) & 255u) * w00 + ((p01 >> 8) & 255u) * w01 + ((p10 >> 8) & 255u) * w10 +
              ((p11 >> 8) & 255u) * w11};
}

// A bilinear tap into one mip level.
inline TexelBlend bilinear(const MipLevel& level, const BilinearAxis& ax, const BilinearAxis& ay) {
  const std::uint32_t* r0 = level.texels.data() + static_cast<std::size_t>(ay.i0) * level.w;
  const std::uint32_t* r1 = level.texels.data() + static_cast<std::size_t>(ay.i1) * level.w;
  return blend_texels(r0[ax.i0], r0[ax.i1], r1[ax.i0], r1[ax.i1], ax, ay);
}

// ---------------------------------------------------------------------------------------------
// Trilinear taps across two levels
// ---------------------------------------------------------------------------------------------

// Below this weight the second mip level is not sampled.
inline constexpr float kMinMipBlend = 1.f / 64.f;

// The mip levels a footprint of `texels` level-0 texels per pixel falls between: l0 and l0 + 1,
// with the weight f of the second (0: l0 alone). `last` is the index of the last level.
inline void mip_level_of_detail(float texels, int last, int& l0, float& f) {
  l0 = 0;
  f = 0.f;
  if (!(texels > 1.f) || last == 0) {
    return;
  }
  const float lod = detail::fast_log2(texels);
  l0 = static_cast<int>(lod);
  f = lod - static_cast<float>(l0);
  if (l0 >= last) {
    l0 = last;
    f = 0.f;
  }
}

// The colour (RGB, 8-bit units) at the surface point (u_m, v_m) for a pixel whose footprint on
// the surface is footprint_m metres across.
inline void sample_mips(const MipChain& chain, double u_m, double v_m, float footprint_m,
                        float* out) {
  const float fu = tile_fraction_u(chain.placement, u_m);
  const float fv = tile_fraction_v(chain.placement, v_m);
  int l0 = 0;
  float f = 0.f;
  mip_level_of_detail(footprint_m * chain.texels_per_m, static_cast<int>(chain.levels.size()) - 1,
                      l0, f);
  const MipLevel& a = chain.levels[static_cast<std::size_t>(l0)];
  bilinear(a, bilinear_axis(fu, a.fw, a.w), bilinear_axis(fv, a.fh, a.h)).store(out);
  if (f > kMinMipBlend) {
    const MipLevel& b = chain.levels[static_cast<std::size_t>(l0) + 1];
    float o2[3];
    bilinear(b, bilinear_axis(fu, b.fw, b.w), bilinear_axis(fv, b.fh, b.h)).store(o2);
    for (int k = 0; k < 3; ++k) {
      out[k] += f * (o2[k] - out[k]);
    }
  }
}

// sample_mips down one vertical line of a surface (one u, one footprint), as the camera
// samples a wall: the levels and the horizontal half of every tap are found once.
class MipColumnSampler {
 public:
  MipColumnSampler(const MipChain& chain, double u_m, float footprint_m)
      : placement_(chain.placement) {
    int l0 = 0;
    mip_level_of_detail(footprint_m * chain.texels_per_m, static_cast<int>(chain.levels.size()) - 1,
                        l0, f_);
    blend_ = f_ > kMinMipBlend;
    a_ = &chain.levels[static_cast<std::size_t>(l0)];
    b_ = &chain.levels[static_cast<std::size_t>(blend_ ? l0 + 1 : l0)];
    const float fu = tile_fraction_u(placement_, u_m);
    ax_a_ = bilinear_axis(fu, a_->fw, a_->w);
    ax_b_ = bilinear_axis(fu, b_->fw, b_->w);
  }

  // The colour (RGB, 8-bit units) at height v_m.
  void sample(double v_m, float* out) const {
    const float fv = tile_fraction_v(placement_, v_m);
    bilinear(*a_, ax_a_, bilinear_axis(fv, a_->fh, a_->h)).store(out);
    if (blend_) {
      float o2[3];
      bilinear(*b_, ax_b_, bilinear_axis(fv, b_->fh, b_->h)).store(o2);
      for (int k = 0; k < 3; ++k) {
        out[k] += f_ * (o2[k] - out[k]);
      }
    }
  }

 private:
  TilePlacement placement_;
  const MipLevel* a_ = nullptr;
  const MipLevel* b_ = nullptr;
  float f_ = 0.f;
  bool blend_ = false;
  BilinearAxis ax_a_{};
  BilinearAxis ax_b_{};
};

}  // namespace bcnav::sim
