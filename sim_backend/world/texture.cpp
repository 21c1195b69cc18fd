// Texture tiles: procedural generators, image files, and Texture::sample over the sampling rule
// of world/texture_sampling.hpp.
//
// The generators use only an integer hash of their own and the basic floating-point
// operations (+, -, *, /, floor), never <random> distributions or transcendental functions,
// so a spec gives the same bytes on every platform and standard library.
#include "sim_backend/world/texture.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <utility>

#include "sim_backend/world/texture_sampling.hpp"

namespace bcnav::sim {

namespace {

// ---------------------------------------------------------------------------------------------
// Hash and periodic value noise
// ---------------------------------------------------------------------------------------------

std::uint32_t mix32(std::uint32_t h) {
  h ^= h >> 16;
  h *= 0x7feb352dU;
  h ^= h >> 15;
  h *= 0x846ca68bU;
  h ^= h >> 16;
  return h;
}

std::uint32_t hash4(std::uint32_t seed, std::uint32_t a, std::uint32_t b = 0, std::uint32_t c = 0) {
  std::uint32_t h = mix32(seed + 0x9e3779b9U);
  h = mix32(h ^ a);
  h = mix32(h ^ (b + 0x632be5abU));
  h = mix32(h ^ (c + 0x85157af5U));
  return h;
}

// Uniform in [0, 1).
double unit(std::uint32_t h) {
  return static_cast<double>(h >> 8) * (1.0 / 16777216.0);
}

std::uint32_t wrap_index(int i, int period) {
  const int m = i % period;
  return static_cast<std::uint32_t>(m < 0 ? m + period : m);
}

double smooth(double t) {
  return t * t * (3.0 - 2.0 * t);
}

double smoothstep(double e0, double e1, double x) {
  return smooth(std::clamp((x - e0) / (e1 - e0), 0.0, 1.0));
}

double lerp(double a, double b, double t) {
  return a + (b - a) * t;
}

// Value noise over the unit tile on a lattice of px by py cells; periodic in the tile, so the
// tile repeats without a seam. In [0, 1).
double value_noise(double s, double t, int px, int py, std::uint32_t seed) {
  const double x = s * px;
  const double y = t * py;
  const double fx = std::floor(x);
  const double fy = std::floor(y);
  const int ix = static_cast<int>(fx);
  const int iy = static_cast<int>(fy);
  const double tx = smooth(x - fx);
  const double ty = smooth(y - fy);
  const auto lattice = [&](int i, int j) {
    return unit(hash4(seed, wrap_index(i, px), wrap_index(j, py)));
  };
  const double v00 = lattice(ix, iy);
  const double v10 = lattice(ix + 1, iy);
  const double v01 = lattice(ix, iy + 1);
  const double v11 = lattice(ix + 1, iy + 1);
  return lerp(lerp(v00, v10, tx), lerp(v01, v11, tx), ty);
}

// Fractal sum of `octaves` value noises, each of twice the frequency and half the amplitude of
// the one before. In [0, 1).
double fbm(double s, double t, int px, int py, int octaves, std::uint32_t seed) {
  double sum = 0.0;
  double norm = 0.0;
  double amp = 1.0;
  for (int k = 0; k < octaves; ++k) {
    sum += amp * value_noise(s, t, px, py, seed + 0x1000193U * static_cast<std::uint32_t>(k));
    norm += amp;
    amp *= 0.5;
    px *= 2;
    py *= 2;
  }
  return sum / norm;
}

// ---------------------------------------------------------------------------------------------
// Colours
// ---------------------------------------------------------------------------------------------

using Rgb = std::array<double, 3>;

Rgb rgb(const cv::Vec3b& c) {
  return {double(c[0]), double(c[1]), double(c[2])};
}

Rgb scale(const Rgb& c, double k) {
  return {c[0] * k, c[1] * k, c[2] * k};
}

Rgb mix(const Rgb& a, const Rgb& b, double t) {
  return {lerp(a[0], b[0], t), lerp(a[1], b[1], t), lerp(a[2], b[2], t)};
}

std::uint8_t to_byte(double v) {
  return static_cast<std::uint8_t>(std::floor(std::clamp(v, 0.0, 255.0) + 0.5));
}

// Fills a square procedural tile from fn(s, t, col, row) -> Rgb, where s in [0,1) runs along
// the surface (u) and t in [0,1) upwards (v); row 0 is the tile's top edge.
template <class Fn>
cv::Mat3b generate(Fn&& fn) {
  constexpr int n = kProceduralTilePx;
  cv::Mat3b tile(n, n);
  for (int r = 0; r < n; ++r) {
    const double t = 1.0 - (r + 0.5) / n;
    for (int c = 0; c < n; ++c) {
      const double s = (c + 0.5) / n;
      const Rgb v = fn(s, t, c, r);
      tile(r, c) = cv::Vec3b(to_byte(v[0]), to_byte(v[1]), to_byte(v[2]));
    }
  }
  return tile;
}

[[noreturn]] void fail(const TextureSpec& spec, const std::string& reason) {
  throw std::runtime_error("texture '" + spec.name + "': " + reason);
}

void need_colors(const TextureSpec& spec, std::size_t min, std::size_t max) {
  const std::size_t n = spec.colors.size();
  if (n < min || n > max) {
    const std::string range =
        min == max ? std::to_string(min) : std::to_string(min) + " to " + std::to_string(max);
    fail(spec, std::string("kind '") + to_string(spec.kind) + "' takes " + range + " colors, got " +
                   std::to_string(n));
  }
}

// A faint multiplicative grain so that even flat patterns are not perfectly uniform.
double grain(double s, double t, std::uint32_t seed, double amount) {
  return 1.0 + amount * (2.0 * fbm(s, t, 32, 32, 2, seed ^ 0x5bd1e995U) - 1.0);
}

// ---------------------------------------------------------------------------------------------
// Generators. Layouts in tile units are documented in docs/world-format.md.
// ---------------------------------------------------------------------------------------------

cv::Mat3b gen_solid(const TextureSpec& spec) {
  need_colors(spec, 1, 1);
  const Rgb c = rgb(spec.colors[0]);
  return generate([&](double, double, int, int) { return c; });
}

// Running bond: 8 courses of 4 bricks per tile, every other course shifted by half a brick.
cv::Mat3b gen_bricks(const TextureSpec& spec) {
  need_colors(spec, 2, 3);
  constexpr int kCourses = 8;
  constexpr int kPerCourse = 4;
  constexpr double kMortarHalf = 0.007;  // tile units
  const Rgb brick = rgb(spec.colors[0]);
  const Rgb mortar = rgb(spec.colors[1]);
  const Rgb brick2 = spec.colors.size() > 2 ? rgb(spec.colors[2]) : brick;
  const std::uint32_t seed = spec.seed;
  return generate([&](double s, double t, int, int) {
    const double y = t * kCourses;
    const int row = static_cast<int>(std::floor(y));
    const double fy = y - row;
    const double x = s * kPerCourse + ((row & 1) != 0 ? 0.5 : 0.0);
    const int col = static_cast<int>(std::floor(x));
    const double fx = x - col;
    const double hy = kMortarHalf * kCourses;
    const double hx = kMortarHalf * kPerCourse;
    const double fine = fbm(s, t, 48, 48, 2, seed + 17U);
    if (fy < hy || fy > 1.0 - hy || fx < hx || fx > 1.0 - hx) {
      return scale(mortar, 0.9 + 0.2 * fine);
    }
    const std::uint32_t h =
        hash4(seed, wrap_index(col, kPerCourse), static_cast<std::uint32_t>(row), 1U);
    const Rgb base = mix(brick, brick2, unit(mix32(h)));
    const double tone = 0.8 + 0.32 * unit(h);
    const double mottle = fbm(s, t, 16, 16, 3, seed + 29U);
    return scale(base, tone * (0.88 + 0.24 * mottle) * (0.95 + 0.1 * fine));
  });
}

// Low-frequency clouds blending the base towards a second colour, and a fine grain.
cv::Mat3b gen_plaster(const TextureSpec& spec) {
  need_colors(spec, 1, 2);
  const Rgb base = rgb(spec.colors[0]);
  const Rgb accent = spec.colors.size() > 1 ? rgb(spec.colors[1]) : scale(base, 0.82);
  const std::uint32_t seed = spec.seed;
  return generate([&](double s, double t, int, int) {
    const double clouds = fbm(s, t, 3, 3, 4, seed);
    const double k = 0.75 * smoothstep(0.3, 0.75, clouds);
    return scale(mix(base, accent, k), grain(s, t, seed, 0.05));
  });
}

// Five boards per tile running along u, each board row cut by two staggered joints, with a
// stretched grain.
cv::Mat3b gen_planks(const TextureSpec& spec) {
  need_colors(spec, 1, 2);
  constexpr int kBoards = 5;
  const Rgb wood = rgb(spec.colors[0]);
  const Rgb dark = spec.colors.size() > 1 ? rgb(spec.colors[1]) : scale(wood, 0.45);
  const std::uint32_t seed = spec.seed;
  return generate([&](double s, double t, int, int) {
    const double y = t * kBoards;
    const int row = static_cast<int>(std::floor(y));
    const double fy = y - row;
    const auto urow = static_cast<std::uint32_t>(row);
    const double joint = unit(hash4(seed, urow, 3U));
    // Position along the board row relative to the first joint, in [0, 1).
    double d = s - joint;
    d -= std::floor(d);
    const int piece = d < 0.5 ? 0 : 1;
    const double to_joint = std::min({d, std::abs(d - 0.5), 1.0 - d});
    if (fy < 0.035 || fy > 0.965 || to_joint < 0.003) {
      return scale(dark, 0.8);
    }
    const std::uint32_t h = hash4(seed, urow, static_cast<std::uint32_t>(piece), 5U);
    const double tone = 0.82 + 0.3 * unit(h);
    // Grain: noise stretched along the board, folded into growth rings.
    const double g = fbm(s + 0.37 * unit(mix32(h)), t, 2, 5 * kBoards * 2, 3, seed + urow);
    double ring = g * 7.0;
    ring -= std::floor(ring);
    const double line = std::abs(2.0 * ring - 1.0);  // 0 at a ring, 1 between rings
    const Rgb c = mix(dark, wood, 0.55 + 0.45 * smoothstep(0.0, 0.6, line));
    return scale(c, tone * grain(s, t, seed, 0.04));
  });
}

// A 4 by 4 grid of square tiles with grout lines; a third colour makes a checkerboard.
cv::Mat3b gen_tiles(const TextureSpec& spec) {
  need_colors(spec, 2, 3);
  constexpr int kTiles = 4;
  constexpr double kGroutHalf = 0.008;  // tile units
  const Rgb tile = rgb(spec.colors[0]);
  const Rgb grout = rgb(spec.colors[1]);
  const Rgb tile2 = spec.colors.size() > 2 ? rgb(spec.colors[2]) : tile;
  const std::uint32_t seed = spec.seed;
  return generate([&](double s, double t, int, int) {
    const double x = s * kTiles;
    const double y = t * kTiles;
    const int cx = static_cast<int>(std::floor(x));
    const int cy = static_cast<int>(std::floor(y));
    const double fx = x - cx;
    const double fy = y - cy;
    const double h = kGroutHalf * kTiles;
    if (fx < h || fx > 1.0 - h || fy < h || fy > 1.0 - h) {
      return scale(grout, grain(s, t, seed, 0.06));
    }
    const Rgb base = ((cx + cy) & 1) != 0 ? tile2 : tile;
    const double tone = 0.94 + 0.1 * unit(hash4(seed, static_cast<std::uint32_t>(cx),
                                                static_cast<std::uint32_t>(cy), 2U));
    const double glaze = 0.97 + 0.06 * fbm(s, t, 8, 8, 2, seed + 41U);
    return scale(base, tone * glaze);
  });
}

// Equal vertical bands, one per colour, across the tile.
cv::Mat3b gen_stripes(const TextureSpec& spec) {
  need_colors(spec, 2, 8);
  const int n = static_cast<int>(spec.colors.size());
  const std::uint32_t seed = spec.seed;
  return generate([&](double s, double t, int, int) {
    const int band = std::min(n - 1, static_cast<int>(std::floor(s * n)));
    return scale(rgb(spec.colors[static_cast<std::size_t>(band)]), grain(s, t, seed, 0.04));
  });
}

// Two by two squares per tile.
cv::Mat3b gen_checkers(const TextureSpec& spec) {
  need_colors(spec, 2, 2);
  const Rgb a = rgb(spec.colors[0]);
  const Rgb b = rgb(spec.colors[1]);
  const std::uint32_t seed = spec.seed;
  return generate([&](double s, double t, int, int) {
    const int cx = s < 0.5 ? 0 : 1;
    const int cy = t < 0.5 ? 0 : 1;
    return scale(((cx + cy) & 1) != 0 ? b : a, grain(s, t, seed, 0.04));
  });
}

// Fractal noise blending two colours (granite, terrazzo), with a per-pixel speckle.
cv::Mat3b gen_noise(const TextureSpec& spec) {
  need_colors(spec, 2, 2);
  const Rgb a = rgb(spec.colors[0]);
  const Rgb b = rgb(spec.colors[1]);
  const std::uint32_t seed = spec.seed;
  return generate([&](double s, double t, int col, int row) {
    const double n = fbm(s, t, 8, 8, 5, seed);
    const double k = smoothstep(0.32, 0.68, n);
    const double speckle =
        unit(hash4(seed, static_cast<std::uint32_t>(col), static_cast<std::uint32_t>(row), 9U));
    return scale(mix(a, b, k), 0.93 + 0.14 * speckle);
  });
}

cv::Mat3b read_image(const TextureSpec& spec) {
  if (spec.image_path.empty()) {
    fail(spec, "an image texture needs a file");
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(spec.image_path, ec)) {
    fail(spec, "image file '" + spec.image_path + "' not found");
  }
  const cv::Mat bgr = cv::imread(spec.image_path, cv::IMREAD_COLOR);
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    fail(spec, "cannot read image file '" + spec.image_path + "' (missing or not an image)");
  }
  if (bgr.cols > kMaxImageTilePx || bgr.rows > kMaxImageTilePx) {
    fail(spec, "image file '" + spec.image_path + "' is " + std::to_string(bgr.cols) + " x " +
                   std::to_string(bgr.rows) + " pixels; an image tile has at most " +
                   std::to_string(kMaxImageTilePx) + " pixels per side");
  }
  cv::Mat3b tile;
  cv::cvtColor(bgr, tile, cv::COLOR_BGR2RGB);
  return tile;
}

constexpr std::array<std::pair<TextureKind, const char*>, 9> kKindNames{{
    {TextureKind::kSolid, "solid"},
    {TextureKind::kBricks, "bricks"},
    {TextureKind::kPlaster, "plaster"},
    {TextureKind::kPlanks, "planks"},
    {TextureKind::kTiles, "tiles"},
    {TextureKind::kStripes, "stripes"},
    {TextureKind::kCheckers, "checkers"},
    {TextureKind::kNoise, "noise"},
    {TextureKind::kImage, "image"},
}};

}  // namespace

Texture::Texture(TextureSpec spec, cv::Mat3b tile)
    : spec_(std::move(spec)), tile_(std::move(tile)) {
  if (!tile_.empty()) {
    const cv::Scalar m = cv::mean(tile_);
    mean_ = cv::Vec3f(static_cast<float>(m[0]), static_cast<float>(m[1]), static_cast<float>(m[2]));
  }
}

cv::Vec3f Texture::sample(double u_m, double v_m) const {
  cv::Vec3f out = mean_;
  if (!tile_.empty()) {
    sample_tile(tile_, place_tile(spec_, tile_.cols, tile_.rows), u_m, v_m, out.val);
  }
  return out;
}

Texture make_texture(const TextureSpec& spec) {
  if (!(spec.tile_m > 0.0) || !std::isfinite(spec.tile_m)) {
    fail(spec, "tile size must be a positive number of metres");
  }
  cv::Mat3b tile;
  switch (spec.kind) {
    case TextureKind::kSolid:
      tile = gen_solid(spec);
      break;
    case TextureKind::kBricks:
      tile = gen_bricks(spec);
      break;
    case TextureKind::kPlaster:
      tile = gen_plaster(spec);
      break;
    case TextureKind::kPlanks:
      tile = gen_planks(spec);
      break;
    case TextureKind::kTiles:
      tile = gen_tiles(spec);
      break;
    case TextureKind::kStripes:
      tile = gen_stripes(spec);
      break;
    case TextureKind::kCheckers:
      tile = gen_checkers(spec);
      break;
    case TextureKind::kNoise:
      tile = gen_noise(spec);
      break;
    case TextureKind::kImage:
      tile = read_image(spec);
      break;
  }
  if (tile.empty()) {
    fail(spec, "unknown texture kind");
  }
  return Texture(spec, std::move(tile));
}

const char* to_string(TextureKind kind) {
  for (const auto& [k, name] : kKindNames) {
    if (k == kind) {
      return name;
    }
  }
  return "unknown";
}

bool texture_kind_from_string(std::string_view name, TextureKind& kind) {
  for (const auto& [k, n] : kKindNames) {
    if (name == n) {
      kind = k;
      return true;
    }
  }
  return false;
}

}  // namespace bcnav::sim
