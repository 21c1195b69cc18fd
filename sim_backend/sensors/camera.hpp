// Pinhole camera: renders the world's textured walls, obstacles, floor and ceiling, lit by the
// world's lights, into an RGB image. Deterministic for a world, a pose and a seed.
#pragma once

#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "sim_backend/world/outline.hpp"
#include "sim_backend/world/texture_sampling.hpp"

namespace bcnav::sim {

struct CameraConfig {
  int width = 256;
  int height = 256;
  double hfov_rad = 0.977;  // 56 deg: the paper's 30 mm lens on a 32 mm sensor
  double height_m = 1.6;    // above the floor
  double forward_m = 0.2;   // ahead of the robot centre
  double noise_std = 0.0;   // Gaussian pixel noise, in 8-bit units
  std::uint32_t seed = 1;
};

class Camera {
 public:
  Camera(const World& world, const Outline& outline, const CameraConfig& config);

  // Renders the view of a robot at `pose` into rgb (width * height * 3 bytes, row-major, RGB).
  void render(const Pose2& pose, std::span<std::uint8_t> rgb);

  const CameraConfig& config() const { return config_; }
  std::size_t bytes() const {
    return static_cast<std::size_t>(config_.width) * static_cast<std::size_t>(config_.height) * 3;
  }

 private:
  struct Light {
    float x, y, z;  // position
    float r, g, b;  // colour * intensity
  };
  // A run of rows [j0, j1) of one column that sees one kind of surface.
  enum class SpanKind : std::uint8_t { kCeiling, kFloor, kFace, kTop, kNothing };
  struct Span {
    int j0 = 0;
    int j1 = 0;
    SpanKind kind = SpanKind::kNothing;
    std::uint32_t hit = 0;  // index into hits_ for kFace and kTop
  };

  // What one column's pixels have in common.
  struct Column {
    double ox = 0.0, oy = 0.0;  // camera position
    double dx = 0.0, dy = 0.0;  // unit horizontal direction of the column's plane
    double inv_n = 1.0;         // 1 / |(1, lateral slope)|: scales row slopes to this column
    double hc = 0.0;            // camera height
    double ceil_h = 0.0;
    bool has_ceiling = false;
  };

  void light_span(int n, float nx, float ny, float nz);
  void resolve_column(const Column& c, std::size_t nhits);
  void shade_span(const Span& span, const Column& c);

  const World& world_;
  const Outline& outline_;
  CameraConfig config_;
  std::mt19937 rng_;
  std::vector<RayHit> hits_;  // scratch, reused per column
  std::vector<int> exit_;     // per hit: index of the exit hit of the same solid, -1 if none
  std::vector<std::uint8_t> is_exit_;
  std::vector<Span> spans_;    // per column
  std::vector<float> column_;  // per column: linear RGB of every row, before quantisation
  // Per span (structure of arrays, so that the lighting loop vectorises): the surface point of
  // each row, and the light falling on it.
  std::vector<float> span_x_, span_y_, span_z_, lit_r_, lit_g_, lit_b_;

  double focal_px_ = 1.0;
  double max_range_ = 1e6;
  std::vector<double> col_fx_, col_fy_;  // per column: unit horizontal direction, robot frame
  std::vector<double> col_inv_n_;        // per column: 1 / |(1, lateral slope)|
  std::vector<double> row_sy_;           // per row: vertical slope of the pixel centre
  std::vector<MipChain> mips_;           // per world texture
  std::vector<Light> lights_;
  float ambient_[3] = {0.f, 0.f, 0.f};
  std::size_t first_solid_id_ = 0;  // surface ids >= this are boxes and cylinders
};

}  // namespace bcnav::sim
