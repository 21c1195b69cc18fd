// Textures for walls, obstacles, floor and ceiling: an RGB tile that repeats over the surface.
//
// A texture is generated once at load time, procedurally from its kind, colours and seed, or
// read from an image file, and sampled in surface coordinates (metres) by the rule of
// world/texture_sampling.hpp.
#pragma once

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace bcnav::sim {

enum class TextureKind {
  kSolid,
  kBricks,
  kPlaster,
  kPlanks,
  kTiles,
  kStripes,
  kCheckers,
  kNoise,
  kImage,
};

// What the world file says about a texture. Two specs with the same kind and colours are the
// "same texture" for the rule that test worlds use only textures no training world uses.
struct TextureSpec {
  std::string name;  // the key used in the world file
  TextureKind kind = TextureKind::kSolid;
  std::vector<cv::Vec3b> colors;  // RGB; meaning depends on kind (base, mortar/grout, ...)
  double tile_m = 1.0;            // size of one repeat of the pattern on the surface, metres
  std::uint32_t seed = 0;         // for the procedural noise
  std::string image_path;         // kImage: resolved path of the file
};

class Texture {
 public:
  Texture() = default;
  Texture(TextureSpec spec, cv::Mat3b tile);

  const TextureSpec& spec() const { return spec_; }
  const cv::Mat3b& tile() const { return tile_; }  // RGB order, not OpenCV's BGR

  // Colour at surface coordinates (u, v) in metres; the tile repeats. Bilinear, RGB, 8-bit
  // units (0..255): the camera's tap at full resolution, by the rule of
  // world/texture_sampling.hpp (u runs along the surface, v upwards; tile row 0 is the tile's
  // top (+v) edge; the tile spans tile_m along u and tile_m * rows / cols along v: procedural
  // tiles are square, an image keeps its aspect ratio). The mean where u or v is not finite.
  cv::Vec3f sample(double u_m, double v_m) const;

  // The mean colour of the tile (RGB, 0..255), for the top-down map and distant fallbacks.
  cv::Vec3f mean() const { return mean_; }

 private:
  TextureSpec spec_;
  cv::Mat3b tile_;
  cv::Vec3f mean_{0.f, 0.f, 0.f};
};

// Builds the tile for a procedural spec (deterministic for a spec) or reads an image spec.
// Throws std::runtime_error naming the texture on failure (for example a missing image file).
Texture make_texture(const TextureSpec& spec);

const char* to_string(TextureKind kind);

// The kind named `name` as written in world files ("bricks", "image", ...), false if unknown.
bool texture_kind_from_string(std::string_view name, TextureKind& kind);

// Side length in pixels of a procedural tile.
inline constexpr int kProceduralTilePx = 256;

// The largest side of an image tile, pixels: a bigger image is refused (its mip chain alone
// would take more than 90 MB).
inline constexpr int kMaxImageTilePx = 4096;

}  // namespace bcnav::sim
