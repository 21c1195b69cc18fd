// Texture sampling: the tile's placement on a surface, its mip pyramid, and the level-0 tap
// straight from the 8-bit tile. The per-pixel taps are inline in the header.
#include "sim_backend/world/texture_sampling.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace bcnav::sim {

namespace {

std::uint32_t pack_rgb(float r, float g, float b) {
  auto q = [](float v) {
    return static_cast<std::uint32_t>(std::lround(std::clamp(v, 0.f, 255.f)));
  };
  return q(r) | (q(g) << 8) | (q(b) << 16);
}

std::uint32_t pack_rgb(const cv::Vec3b& c) {
  return std::uint32_t{c[0]} | (std::uint32_t{c[1]} << 8) | (std::uint32_t{c[2]} << 16);
}

// Whether coordinate x (metres) lies within 2^52 tile lengths, where tile_fraction_u/v hold;
// from 2^52 up every double is an integer, a whole number of tiles: fraction 0.
bool within_fraction_range(double x, double per_m) {
  return std::abs(x * per_m) < 0x1p52;
}

}  // namespace

TilePlacement place_tile(const TextureSpec& spec, int cols, int rows) {
  TilePlacement p;
  p.tile_u_m = spec.tile_m > 0.0 ? spec.tile_m : 1.0;
  p.tile_v_m = p.tile_u_m * rows / cols;
  p.per_u_m = 1.0 / p.tile_u_m;
  p.per_v_m = 1.0 / p.tile_v_m;
  return p;
}

MipChain make_mip_chain(const Texture& texture) {
  cv::Mat3f level;
  if (texture.tile().empty()) {
    const cv::Vec3f m = texture.mean();
    level = cv::Mat3f(1, 1, m);
  } else {
    texture.tile().convertTo(level, CV_32FC3);
  }
  MipChain chain;
  chain.placement = place_tile(texture.spec(), level.cols, level.rows);
  chain.texels_per_m = static_cast<float>(level.cols / chain.placement.tile_u_m);
  while (true) {
    MipLevel ml;
    ml.w = level.cols;
    ml.h = level.rows;
    ml.fw = static_cast<float>(ml.w);
    ml.fh = static_cast<float>(ml.h);
    ml.texels.resize(static_cast<std::size_t>(ml.w) * ml.h);
    for (int r = 0; r < ml.h; ++r) {
      const cv::Vec3f* row = level.ptr<cv::Vec3f>(r);
      for (int c = 0; c < ml.w; ++c) {
        ml.texels[static_cast<std::size_t>(r) * ml.w + c] =
            pack_rgb(row[c][0], row[c][1], row[c][2]);
      }
    }
    chain.levels.push_back(std::move(ml));
    if (level.cols == 1 && level.rows == 1) {
      break;
    }
    cv::Mat3f next;
    cv::resize(level, next, cv::Size(std::max(1, level.cols / 2), std::max(1, level.rows / 2)), 0,
               0, cv::INTER_AREA);
    level = next;
  }
  return chain;
}

bool sample_tile(const cv::Mat3b& tile, const TilePlacement& placement, double u_m, double v_m,
                 float* out) {
  if (tile.empty() || !std::isfinite(u_m) || !std::isfinite(v_m)) {
    return false;
  }
  const float fu =
      within_fraction_range(u_m, placement.per_u_m) ? tile_fraction_u(placement, u_m) : 0.f;
  const float fv =
      within_fraction_range(v_m, placement.per_v_m) ? tile_fraction_v(placement, v_m) : 0.f;
  const BilinearAxis ax = bilinear_axis(fu, static_cast<float>(tile.cols), tile.cols);
  const BilinearAxis ay = bilinear_axis(fv, static_cast<float>(tile.rows), tile.rows);
  blend_texels(pack_rgb(tile(ay.i0, ax.i0)), pack_rgb(tile(ay.i0, ax.i1)),
               pack_rgb(tile(ay.i1, ax.i0)), pack_rgb(tile(ay.i1, ax.i1)), ax, ay)
      .store(out);
  return true;
}

}  // namespace bcnav::sim
