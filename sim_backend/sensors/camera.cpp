// Pinhole camera renderer.
//
// The optical axis is horizontal and the camera does not roll, so every image column is a
// vertical plane at a fixed azimuth. Each column casts one 2D ray through the world outline,
// which gives every wall, box side and cylinder wall that the column's plane crosses, nearest
// first. A pixel of the column is the ray z(t) = h_cam + k t in that plane (t: horizontal
// distance, k: the pixel's vertical slope); going through the crossings in order:
//   - it meets the ceiling (z = ceiling_height) or the floor (z = 0) if it gets there first;
//   - it meets a crossing's face if z(t) <= height there;
//   - a ray that passes over the entry edge of a box or cylinder and drops below its top before
//     the exit edge meets the top;
//   - otherwise it passes over (a wall lower than the ceiling) and goes on.
// k falls monotonically from the top row to the bottom one, so each of these tests splits the
// rows still unresolved into two runs; the column is resolved into a handful of spans of rows
// first, then each span is shaded.
//
// Surfaces are textured with mip-mapped tiles (trilinear, by the pixel's footprint, by the rule
// of world/texture_sampling.hpp), lit by the world's ambient light plus Lambert point lights
// with 1 / (1 + d^2) falloff (no shadows).
#include "sim_backend/sensors/camera.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sim_backend/sensors/gaussian.hpp"

namespace bcnav::sim {

namespace {

const NormalTable& normal_table() {
  static const NormalTable table;
  return table;
}

// Footprint of a pixel (metres on the surface) at horizontal distance t, for a ray rising k
// per metre, on a surface whose normal makes cos_i with the ray: the square-on footprint
// t * slant / f, stretched by 1 / cos_i in one direction; the geometric mean picks the level.
inline float footprint(float t, float slant, float inv_f, float cos_i) {
  return t * slant * inv_f / std::sqrt(std::max(0.05f, cos_i));
}

}  // namespace

Camera::Camera(const World& world, const Outline& outline, const CameraConfig& config)
    : world_(world), outline_(outline), config_(config), rng_(config.seed) {
  if (config_.width <= 0 || config_.height <= 0 || config_.width > 8192 || config_.height > 8192) {
    throw std::invalid_argument("camera: image size must be 1..8192 pixels per side, got " +
                                std::to_string(config_.width) + "x" +
                                std::to_string(config_.height));
  }
  if (!(config_.hfov_rad > 0.0 && config_.hfov_rad < 3.1)) {
    throw std::invalid_argument("camera: hfov_rad must be in (0, 3.1), got " +
                                std::to_string(config_.hfov_rad));
  }
  if (!(config_.height_m > 0.0)) {
    throw std::invalid_argument("camera: height_m must be above the floor");
  }
  if (!(config_.noise_std >= 0.0)) {
    throw std::invalid_argument("camera: noise_std must be >= 0");
  }

  // Textures referenced by the geometry must exist.
  const std::size_t ntex = world_.textures.size();
  auto check_tex = [&](TextureId id, const char* what) {
    if (id >= ntex) {
      throw std::invalid_argument(std::string("camera: ") + what + " uses texture " +
                                  std::to_string(id) + " but the world has " +
                                  std::to_string(ntex) + " textures");
    }
  };
  for (const OutlineSegment& s : outline_.segments) {
    check_tex(s.texture, "a wall or box");
  }
  for (const OutlineCircle& c : outline_.circles) {
    check_tex(c.texture, "a cylinder");
  }
  check_tex(world_.floor_texture, "the floor");
  check_tex(world_.ceiling_texture, "the ceiling");

  const int W = config_.width;
  const int H = config_.height;
  focal_px_ = 0.5 * W / std::tan(0.5 * config_.hfov_rad);

  row_sy_.resize(static_cast<std::size_t>(H));
  for (int j = 0; j < H; ++j) {
    row_sy_[j] = (0.5 * H - (j + 0.5)) / focal_px_;
  }

  col_fx_.resize(static_cast<std::size_t>(W));
  col_fy_.resize(static_cast<std::size_t>(W));
  col_inv_n_.resize(static_cast<std::size_t>(W));
  for (int i = 0; i < W; ++i) {
    const double sx = (0.5 * W - (i + 0.5)) / focal_px_;  // column 0 is the left: +y (CCW)
    const double inv_n = 1.0 / std::sqrt(1.0 + sx * sx);
    col_fx_[i] = inv_n;
    col_fy_[i] = sx * inv_n;
    col_inv_n_[i] = inv_n;
  }

  // Columns see as far as there is geometry; the range only has to exceed any world.
  max_range_ = 1e6;

  const std::size_t capacity = outline_.segments.size() + 2 * outline_.circles.size() + 1;
  hits_.reserve(capacity);
  exit_.resize(capacity);
  is_exit_.resize(capacity);
  spans_.reserve(4 * capacity + 4);  // per crossing at most ceiling, floor, face and top
  column_.resize(static_cast<std::size_t>(H) * 3);
  for (std::vector<float>* v : {&span_x_, &span_y_, &span_z_, &lit_r_, &lit_g_, &lit_b_}) {
    v->resize(static_cast<std::size_t>(H));
  }

  // Mip pyramids of every texture.
  mips_.reserve(ntex);
  for (const Texture& tex : world_.textures) {
    mips_.push_back(make_mip_chain(tex));
  }

  for (const PointLight& l : world_.lighting.lights) {
    lights_.push_back({static_cast<float>(l.position.x()), static_cast<float>(l.position.y()),
                       static_cast<float>(l.position.z()),
                       static_cast<float>(l.color.x() * l.intensity),
                       static_cast<float>(l.color.y() * l.intensity),
                       static_cast<float>(l.color.z() * l.intensity)});
  }
  for (int k = 0; k < 3; ++k) {
    ambient_[k] = static_cast<float>(world_.lighting.ambient[k]);
  }
  first_solid_id_ = world_.walls.size();

  if (config_.noise_std > 0.0) {
    (void)normal_table();  // build it now, not in the first frame
  }
}

void Camera::light_span(int n, float nx, float ny, float nz) {
  const float* px = span_x_.data();
  const float* py = span_y_.data();
  const float* pz = span_z_.data();
  float* lr = lit_r_.data();
  float* lg = lit_g_.data();
  float* lb = lit_b_.data();
  for (int q = 0; q < n; ++q) {
    lr[q] = ambient_[0];
    lg[q] = ambient_[1];
    lb[q] = ambient_[2];
  }
  for (const Light& l : lights_) {
    // A vertical face (nz = 0) has one x, y for the whole span: a light behind it lights none
    // of it.
    if (nz == 0.f && n > 0 && nx * (l.x - px[0]) + ny * (l.y - py[0]) <= 0.f) {
      continue;
    }
    for (int q = 0; q < n; ++q) {
      const float dx = l.x - px[q];
      const float dy = l.y - py[q];
      const float dz = l.z - pz[q];
      const float d2 = std::max(dx * dx + dy * dy + dz * dz, 1e-12f);
      const float ndotl = nx * dx + ny * dy + nz * dz;  // times |d|
      const float w = ndotl > 0.f ? ndotl / (std::sqrt(d2) * (1.f + d2)) : 0.f;
      lr[q] += w * l.r;
      lg[q] += w * l.g;
      lb[q] += w * l.b;
    }
  }
}

void Camera::resolve_column(const Column& c, std::size_t nhits) {
  const int H = config_.height;
  const double inv_n = c.inv_n;
  const double rows_per_slope = focal_px_ / inv_n;
  auto k_of = [&](int j) { return row_sy_[static_cast<std::size_t>(j)] * inv_n; };
  auto estimate = [&](double K) {
    const double e = std::ceil(0.5 * H - 0.5 - K * rows_per_slope);
    return e <= 0.0 ? 0 : e >= H ? H : static_cast<int>(e);
  };
  // The first row whose slope is <= K (or < K); H if there is none. Rows fall in slope.
  auto first_le = [&](double K) {
    int j = estimate(K);
    while (j > 0 && k_of(j - 1) <= K) {
      --j;
    }
    while (j < H && k_of(j) > K) {
      ++j;
    }
    return j;
  };
  auto first_lt = [&](double K) {
    int j = estimate(K);
    while (j > 0 && k_of(j - 1) < K) {
      --j;
    }
    while (j < H && k_of(j) >= K) {
      ++j;
    }
    return j;
  };

  spans_.clear();
  auto emit = [&](SpanKind kind, int j0, int j1, std::size_t hit) {
    if (j0 < j1) {
      spans_.push_back({j0, j1, kind, static_cast<std::uint32_t>(hit)});
    }
  };
  // Rows [top, bot) are still unresolved: they have passed over every crossing so far.
  int top = 0;
  int bot = H;
  for (std::size_t m = 0; m < nhits && top < bot; ++m) {
    const RayHit& h = hits_[m];
    const double t = h.distance;
    if (c.has_ceiling) {  // rising at least this steeply: the ceiling comes first
      const int jc = std::clamp(first_lt((c.ceil_h - c.hc) / t), top, bot);
      emit(SpanKind::kCeiling, top, jc, 0);
      top = jc;
    }
    const int jf = std::clamp(first_le(-c.hc / t), top, bot);  // falling this steeply: floor
    emit(SpanKind::kFloor, jf, bot, 0);
    bot = jf;
    const int jh = std::clamp(first_le((h.height - c.hc) / t), top, bot);  // below the top edge
    emit(SpanKind::kFace, jh, bot, m);
    bot = jh;
    if (exit_[m] >= 0 && h.height < c.hc) {
      // Over the entry edge; the top if it gets below the height before the exit edge.
      const double t_exit = hits_[static_cast<std::size_t>(exit_[m])].distance;
      const int jt = std::clamp(first_lt((h.height - c.hc) / t_exit), top, bot);
      emit(SpanKind::kTop, jt, bot, m);
      bot = jt;
    }
  }
  if (top < bot) {  // over everything: ceiling or floor at their own distance
    const int jz = std::clamp(first_le(0.0), top, bot);
    const int jn = std::clamp(first_lt(0.0), top, bot);
    emit(c.has_ceiling ? SpanKind::kCeiling : SpanKind::kNothing, top, jz, 0);
    emit(SpanKind::kNothing, jz, jn, 0);  // exactly level, nothing in range
    emit(SpanKind::kFloor, jn, bot, 0);
  }
}

void Camera::shade_span(const Span& span, const Column& c) {
  const float inv_f = static_cast<float>(1.0 / focal_px_);
  float* out = column_.data();
  switch (span.kind) {
    case SpanKind::kNothing:
      for (int j = span.j0; j < span.j1; ++j) {
        float* o = out + 3 * static_cast<std::size_t>(j);
        o[0] = o[1] = o[2] = 0.f;
      }
      return;

    case SpanKind::kCeiling:
    case SpanKind::kFloor:
    case SpanKind::kTop: {
      // A horizontal plane at height z, textured in world x / y.
      double z = 0.0;
      float nz = 1.f;
      TextureId tex = world_.floor_texture;
      if (span.kind == SpanKind::kCeiling) {
        z = c.ceil_h;
        nz = -1.f;
        tex = world_.ceiling_texture;
      } else if (span.kind == SpanKind::kTop) {
        z = hits_[span.hit].height;
        tex = hits_[span.hit].texture;
      }
      const MipChain& chain = mips_[tex];
      const double rise = z - c.hc;
      const int n = span.j1 - span.j0;
      for (int q = 0; q < n; ++q) {
        const std::size_t j = static_cast<std::size_t>(span.j0) + static_cast<std::size_t>(q);
        const double k = row_sy_[j] * c.inv_n;
        const double t = rise / k;
        const double x = c.ox + t * c.dx;
        const double y = c.oy + t * c.dy;
        const float fk = static_cast<float>(k);
        const float slant = std::sqrt(1.f + fk * fk);
        sample_mips(chain, x, y,
                    footprint(static_cast<float>(t), slant, inv_f, std::abs(fk) / slant),
                    out + 3 * j);
        span_x_[q] = static_cast<float>(x);
        span_y_[q] = static_cast<float>(y);
        span_z_[q] = static_cast<float>(z);
      }
      light_span(n, 0.f, 0.f, nz);
      break;
    }

    case SpanKind::kFace: {
      // A vertical face at one distance: the horizontal texture coordinate, the mip level and
      // the horizontal half of every bilinear tap are the same for the whole span.
      const RayHit& h = hits_[span.hit];
      const MipChain& chain = mips_[h.texture];
      const float t = static_cast<float>(h.distance);
      const float nx = static_cast<float>(h.normal.x());
      const float ny = static_cast<float>(h.normal.y());
      const float px = static_cast<float>(h.point.x());
      const float py = static_cast<float>(h.point.y());
      const float cos_h = std::abs(nx * static_cast<float>(c.dx) + ny * static_cast<float>(c.dy));
      const float km =
          static_cast<float>(row_sy_[static_cast<std::size_t>((span.j0 + span.j1) / 2)] * c.inv_n);
      const float slant_m = std::sqrt(1.f + km * km);
      const MipColumnSampler sampler(chain, h.u_m, footprint(t, slant_m, inv_f, cos_h / slant_m));
      const int n = span.j1 - span.j0;
      for (int q = 0; q < n; ++q) {
        const int j = span.j0 + q;
        const double z = c.hc + row_sy_[static_cast<std::size_t>(j)] * c.inv_n * h.distance;
        sampler.sample(z, out + 3 * static_cast<std::size_t>(j));
        span_x_[q] = px;
        span_y_[q] = py;
        span_z_[q] = static_cast<float>(z);
      }
      light_span(n, nx, ny, 0.f);
      break;
    }
  }
  // Albedo times light.
  float* o = out + 3 * static_cast<std::size_t>(span.j0);
  const int n = span.j1 - span.j0;
  for (int q = 0; q < n; ++q, o += 3) {
    o[0] *= lit_r_[q];
    o[1] *= lit_g_[q];
    o[2] *= lit_b_[q];
  }
}

void Camera::render(const Pose2& pose, std::span<std::uint8_t> rgb) {
  if (rgb.size() < bytes()) {
    throw std::invalid_argument("camera: image buffer has " + std::to_string(rgb.size()) +
                                " bytes, need " + std::to_string(bytes()));
  }
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.yaw)) {
    throw std::invalid_argument("camera: the pose is not finite (x " + std::to_string(pose.x) +
                                ", y " + std::to_string(pose.y) + ", yaw " +
                                std::to_string(pose.yaw) + ")");
  }
  const int W = config_.width;
  const int H = config_.height;
  const double cyaw = std::cos(pose.yaw);
  const double syaw = std::sin(pose.yaw);
  Column c;
  c.ox = pose.x + config_.forward_m * cyaw;
  c.oy = pose.y + config_.forward_m * syaw;
  c.hc = config_.height_m;
  c.ceil_h = world_.ceiling_height;
  c.has_ceiling = c.ceil_h > c.hc;
  const Eigen::Vector2d origin(c.ox, c.oy);

  const bool noisy = config_.noise_std > 0.0;
  const float noise_std = static_cast<float>(config_.noise_std);
  const NormalTable* table = noisy ? &normal_table() : nullptr;
  std::uint32_t noise_bits = 0;
  int noise_avail = 0;

  for (int i = 0; i < W; ++i) {
    const std::size_t ci = static_cast<std::size_t>(i);
    c.dx = cyaw * col_fx_[ci] - syaw * col_fy_[ci];
    c.dy = syaw * col_fx_[ci] + cyaw * col_fy_[ci];
    c.inv_n = col_inv_n_[ci];
    cast_ray_all(outline_, origin, Eigen::Vector2d(c.dx, c.dy), max_range_, hits_);

    // Merge duplicates (a ray through a box corner crosses two of its sides at one point) and
    // drop everything behind the first crossing that no pixel of this column can see past.
    const double kmax = std::max(0.0, row_sy_.front() * c.inv_n);
    std::size_t n = 0;
    for (std::size_t m = 0; m < hits_.size(); ++m) {
      const RayHit& h = hits_[m];
      if (n > 0 && h.surface_id == hits_[n - 1].surface_id &&
          h.distance - hits_[n - 1].distance < 1e-9) {
        continue;
      }
      if (n != m) {
        hits_[n] = h;
      }
      ++n;
      if (c.hc + kmax * h.distance <= h.height || (c.has_ceiling && h.height >= c.ceil_h)) {
        break;
      }
    }
    // Pair the entry and exit crossings of each box and cylinder.
    for (std::size_t m = 0; m < n; ++m) {
      exit_[m] = -1;
      is_exit_[m] = 0;
    }
    for (std::size_t m = 0; m < n; ++m) {
      if (hits_[m].surface_id < first_solid_id_ || is_exit_[m]) {
        continue;
      }
      for (std::size_t q = m + 1; q < n; ++q) {
        if (hits_[q].surface_id == hits_[m].surface_id) {
          exit_[m] = static_cast<int>(q);
          is_exit_[q] = 1;
          break;
        }
      }
    }

    resolve_column(c, n);
    for (const Span& s : spans_) {
      shade_span(s, c);
    }

    // Quantise, with the noise drawn in a fixed order: column by column, top to bottom, R G B.
    std::uint8_t* out = rgb.data() + ci * 3;
    const std::size_t stride = static_cast<std::size_t>(W) * 3;
    for (int j = 0; j < H; ++j, out += stride) {
      const float* v = column_.data() + 3 * static_cast<std::size_t>(j);
      for (int ch = 0; ch < 3; ++ch) {
        float x = v[ch];
        if (noisy) {
          if (noise_avail == 0) {
            noise_bits = static_cast<std::uint32_t>(rng_());
            noise_avail = 2;
          }
          x += noise_std * (*table)[noise_bits];
          noise_bits >>= NormalTable::kBits;
          --noise_avail;
        }
        // x >= 0 here, so adding one half and truncating rounds to nearest.
        // NOLINTNEXTLINE(bugprone-incorrect-roundings)
        out[ch] = static_cast<std::uint8_t>(std::clamp(x, 0.f, 255.f) + 0.5f);
      }
    }
  }
}

}  // namespace bcnav::sim
