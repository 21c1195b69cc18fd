// Data augmentation: the draws, the colour matrix and lookup table they make, the per-pixel
// pass, and the text form of the configuration (see augment.hpp for the definitions).
#include "firmware_like/learn/augment.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <string>
#include <system_error>

namespace bcnav::fw::learn {
namespace {

// Rec. 601 luminance weights.
constexpr float kLumR = 0.299f;
constexpr float kLumG = 0.587f;
constexpr float kLumB = 0.114f;

// Irwin-Hall n = 4 over 4-bit uniforms: mean 4 * 7.5, variance 4 * (16^2 - 1) / 12 = 85.
constexpr float kNibbleSumMean = 30.0f;
constexpr float kNibbleSumInvSd = 0.10846523f;  // 1 / sqrt(85)

struct FieldSpec {
  const char* key;
  float AugmentConfig::*field;
  float lo;
  float hi;
};

constexpr FieldSpec kFields[] = {
    {"flip", &AugmentConfig::flip, 0.0f, 1.0f},
    {"brightness", &AugmentConfig::brightness, 0.0f, 1.0f},
    {"contrast", &AugmentConfig::contrast, 0.0f, 1.0f},
    {"gamma", &AugmentConfig::gamma, 0.0f, 3.0f},
    {"saturation", &AugmentConfig::saturation, 0.0f, 1.0f},
    {"hue", &AugmentConfig::hue, 0.0f, 1.0f},
    {"channel_shuffle", &AugmentConfig::channel_shuffle, 0.0f, 1.0f},
    {"grayscale", &AugmentConfig::grayscale, 0.0f, 1.0f},
    {"noise", &AugmentConfig::noise, 0.0f, 0.25f},
};
constexpr std::size_t kFieldCount = sizeof kFields / sizeof kFields[0];

std::string format_float(float v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::string known_keys() {
  std::string keys;
  for (const auto& f : kFields) {
    if (!keys.empty()) keys += ", ";
    keys += f.key;
  }
  return keys + ", or the presets none, default";
}

// True when [a, a+an) and [b, b+bn) share bytes but do not start at the same address.
bool partly_overlap(const void* a, std::size_t an, const void* b, std::size_t bn) {
  const auto pa = reinterpret_cast<std::uintptr_t>(a);
  const auto pb = reinterpret_cast<std::uintptr_t>(b);
  if (pa == pb || an == 0 || bn == 0) return false;
  return pa < pb + bn && pb < pa + an;
}

using Mat3 = std::array<float, 9>;  // row-major

constexpr Mat3 kIdentity{1, 0, 0, 0, 1, 0, 0, 0, 1};

Mat3 multiply(const Mat3& a, const Mat3& b) {
  Mat3 c{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      float s = 0.0f;
      for (int k = 0; k < 3; ++k) s += a[i * 3 + k] * b[k * 3 + j];
      c[i * 3 + j] = s;
    }
  }
  return c;
}

Mat3 gray_matrix() {
  return {kLumR, kLumG, kLumB, kLumR, kLumG, kLumB, kLumR, kLumG, kLumB};
}

bool uses_matrix(const AugmentParams& p) {
  return p.permutation[0] != 0 || p.permutation[1] != 1 || p.permutation[2] != 2 ||
         p.saturation != 1.0f || p.hue != 0.0f || p.grayscale;
}

// M = Gray * Hue * Saturation * Permutation.
Mat3 colour_matrix(const AugmentParams& p) {
  Mat3 perm{};
  for (int k = 0; k < 3; ++k) perm[k * 3 + p.permutation[k]] = 1.0f;
  Mat3 m = perm;
  if (p.saturation != 1.0f) {
    const Mat3 g = gray_matrix();
    Mat3 sat{};
    for (int i = 0; i < 9; ++i) sat[i] = p.saturation * kIdentity[i] + (1.0f - p.saturation) * g[i];
    m = multiply(sat, m);
  }
  if (p.hue != 0.0f) {
    // Rodrigues' rotation about k = (1,1,1)/sqrt(3): R = cI + s[k]x + (1-c) k k^T.
    const float c = std::cos(p.hue);
    const float a = (1.0f - c) / 3.0f;
    const float b = std::sin(p.hue) / std::numbers::sqrt3_v<float>;
    const Mat3 rot{c + a, a - b, a + b, a + b, c + a, a - b, a - b, a + b, c + a};
    m = multiply(rot, m);
  }
  if (p.grayscale) m = multiply(gray_matrix(), m);
  return m;
}

constexpr int kChunk = 64;  // pixels per pass of the colour stage (its planes live on the stack)

// What one image's colour stage does to each pixel x: y = A x + offset (the colour matrix with
// contrast and brightness folded in: A = f M, offset = 255 ((1 - f) m + b)); then, with gamma,
// y rounded and clamped to a level and replaced by the table's 255 (level/255)^g; then noise;
// then rounding and clamping to a byte.
struct ColourStage {
  Mat3 a = kIdentity;
  float offset = 0.0f;  // the same for R, G and B
  bool affine = false;
  bool gamma = false;
  std::array<float, 256> gamma_lut{};
  float noise_scale = 0.0f;  // levels per unit of a nibble sum's deviation from its mean; 0 = off
};

// ln(v / 255) for every byte value (ln 0 = -inf, so exp(g ln 0) = 0), for the gamma table.
const std::array<float, 256>& log_levels() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int v = 0; v < 256; ++v) t[v] = std::log(static_cast<float>(v) / 255.0f);
    return t;
  }();
  return table;
}

inline float clamp_level(float v) {
  return std::min(std::max(v, 0.0f), 255.0f);
}

// n <= 3 * kChunk noise values: four per 64-bit draw (the last draw's spare values are
// dropped), each the sum of four of its 4-bit nibbles (SWAR additions), centred and scaled. The
// draws go through a local copy of the generator (kept in registers) into 16-bit sums first; their
// conversion to floats is a loop of its own, which vectorises.
void fill_noise(nn::Rng& rng, float scale, float* out, int n) {
  std::uint16_t sums[3 * kChunk + 3];
  nn::Rng local = rng;
  for (int i = 0; i < n; i += 4) {
    const std::uint64_t x = local.next();
    const std::uint64_t pairs = (x & 0x0F0F0F0F0F0F0F0Full) + ((x >> 4) & 0x0F0F0F0F0F0F0F0Full);
    const std::uint64_t quads =
        (pairs & 0x00FF00FF00FF00FFull) + ((pairs >> 8) & 0x00FF00FF00FF00FFull);
    for (int k = 0; k < 4; ++k) sums[i + k] = static_cast<std::uint16_t>(quads >> (16 * k));
  }
  rng = local;
  for (int i = 0; i < n; ++i) out[i] = (static_cast<float>(sums[i]) - kNibbleSumMean) * scale;
}

// Rounds to the nearest level and clamps to 0..255. Through int16, whose min and max every
// SIMD instruction set has (SSE2 has none for floats that keeps IEEE semantics, nor for int32).
// The values stay far inside int16: a row of A sums to at most 2 * 3 * sqrt(3) in absolute
// value, the offset to 2 * 255, the noise to 3.25 * 0.25 * 255, so |y| < 3500.
inline std::int16_t to_level(float v) {
  const auto q = static_cast<std::int16_t>(static_cast<int>(v + 0.5f));
  const std::int16_t low = q > 0 ? q : std::int16_t{0};
  return low < 255 ? low : std::int16_t{255};
}

// The colour stage on n <= kChunk pixels, as 3n interleaved values; src and dst may be the
// same (the chunk is read whole before it is written).
void colour_chunk(const ColourStage& s, nn::Rng& rng, const std::uint8_t* src, std::uint8_t* dst,
                  int n) {
  const int values = 3 * n;
  float v[3 * kChunk];
  if (s.affine) {
    float x[3 * kChunk];
    for (int i = 0; i < values; ++i) x[i] = static_cast<float>(src[i]);
    const Mat3& a = s.a;
    const float offset = s.offset;
    for (int i = 0; i < n; ++i) {
      const float x0 = x[3 * i], x1 = x[3 * i + 1], x2 = x[3 * i + 2];
      v[3 * i] = a[0] * x0 + a[1] * x1 + a[2] * x2 + offset;
      v[3 * i + 1] = a[3] * x0 + a[4] * x1 + a[5] * x2 + offset;
      v[3 * i + 2] = a[6] * x0 + a[7] * x1 + a[8] * x2 + offset;
    }
  } else {
    for (int i = 0; i < values; ++i) v[i] = static_cast<float>(src[i]);
  }
  if (s.gamma) {
    std::int16_t level[3 * kChunk];
    for (int i = 0; i < values; ++i) level[i] = to_level(v[i]);
    for (int i = 0; i < values; ++i) v[i] = s.gamma_lut[level[i]];
  }
  if (s.noise_scale > 0.0f) {
    float noise[3 * kChunk + 3];
    fill_noise(rng, s.noise_scale, noise, values);
    for (int i = 0; i < values; ++i) v[i] += noise[i];
  }
  for (int i = 0; i < values; ++i) dst[i] = static_cast<std::uint8_t>(to_level(v[i]));
}

// out = in mirrored left-right; reads both pixels of a pair before writing, so in == out works.
void mirror_rows(const std::uint8_t* in, std::uint8_t* out, int w, int h) {
  const std::size_t row = static_cast<std::size_t>(w) * 3;
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* src = in + static_cast<std::size_t>(y) * row;
    std::uint8_t* dst = out + static_cast<std::size_t>(y) * row;
    for (int x = 0, xr = w - 1; x <= xr; ++x, --xr) {
      const std::uint8_t l0 = src[3 * x], l1 = src[3 * x + 1], l2 = src[3 * x + 2];
      const std::uint8_t r0 = src[3 * xr], r1 = src[3 * xr + 1], r2 = src[3 * xr + 2];
      dst[3 * x] = r0;
      dst[3 * x + 1] = r1;
      dst[3 * x + 2] = r2;
      dst[3 * xr] = l0;
      dst[3 * xr + 1] = l1;
      dst[3 * xr + 2] = l2;
    }
  }
}

// Mean luminance (0..1) of the image after the colour matrix: the matrix is linear, so it is
// the matrix applied to the mean colour. The channel sums go through 48 lane sums (16 pixels
// per block), a loop that vectorises; a uint32 lane holds 2^32 / 255 blocks (268 million
// pixels), and check_image allows no more than 2^24.
float mean_luminance(const Mat3& m, std::span<const std::uint8_t> in) {
  constexpr std::size_t kBlock = 48;
  std::uint32_t lanes[kBlock] = {};
  const std::size_t blocks = in.size() / kBlock;
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::uint8_t* p = in.data() + b * kBlock;
    for (std::size_t k = 0; k < kBlock; ++k) lanes[k] += p[k];
  }
  std::uint64_t sum[3] = {0, 0, 0};
  for (std::size_t k = 0; k < kBlock; ++k) sum[k % 3] += lanes[k];
  for (std::size_t i = blocks * kBlock; i < in.size(); ++i) sum[i % 3] += in[i];
  const float n = static_cast<float>(in.size() / 3);
  const float mean[3] = {static_cast<float>(sum[0]) / n, static_cast<float>(sum[1]) / n,
                         static_cast<float>(sum[2]) / n};
  float out[3];
  for (int i = 0; i < 3; ++i) {
    out[i] = clamp_level(m[i * 3] * mean[0] + m[i * 3 + 1] * mean[1] + m[i * 3 + 2] * mean[2]);
  }
  return (kLumR * out[0] + kLumG * out[1] + kLumB * out[2]) / 255.0f;
}

void check_image(int w, int h, std::size_t in_size, std::size_t out_size) {
  if (w < 1 || h < 1) {
    throw std::invalid_argument("augment: image size " + std::to_string(w) + "x" +
                                std::to_string(h) + " is not positive");
  }
  if (static_cast<std::int64_t>(w) * h > (std::int64_t{1} << 24)) {
    throw std::invalid_argument("augment: image size " + std::to_string(w) + "x" +
                                std::to_string(h) + " is over 2^24 pixels");
  }
  const std::size_t expected = static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3;
  if (in_size != expected) {
    throw std::invalid_argument("augment: input has " + std::to_string(in_size) + " bytes, a " +
                                std::to_string(w) + "x" + std::to_string(h) + " RGB image has " +
                                std::to_string(expected));
  }
  if (out_size != in_size) {
    throw std::invalid_argument("augment: output has " + std::to_string(out_size) +
                                " bytes, the input " + std::to_string(in_size));
  }
}

}  // namespace

bool AugmentConfig::any() const {
  for (const auto& f : kFields) {
    if (this->*f.field != 0.0f) return true;
  }
  return false;
}

AugmentConfig default_augment() {
  AugmentConfig c;
  c.flip = 0.5f;
  c.brightness = 0.2f;
  c.contrast = 0.2f;
  c.gamma = 0.2f;
  c.saturation = 0.3f;
  c.hue = 0.05f;
  c.channel_shuffle = 0.0f;
  c.grayscale = 0.05f;
  c.noise = 0.02f;
  return c;
}

std::optional<std::string> validate(const AugmentConfig& c) {
  for (const auto& f : kFields) {
    const float v = c.*f.field;
    if (!(v >= f.lo && v <= f.hi)) {  // NaN fails too
      return "augment: " + std::string(f.key) + "=" + format_float(v) + " is out of range [" +
             format_float(f.lo) + ", " + format_float(f.hi) + "]";
    }
  }
  return std::nullopt;
}

std::optional<std::string> parse_augment(std::string_view text, AugmentConfig& out) {
  const std::string quoted = "augment \"" + std::string(text) + "\": ";
  if (trim(text).empty()) return quoted + "empty (write none to switch augmentation off)";
  AugmentConfig c;
  bool given[kFieldCount] = {};
  std::string_view rest = text;
  while (true) {
    const std::size_t comma = rest.find(',');
    const std::string_view item = trim(rest.substr(0, comma));
    if (item.empty()) return quoted + "empty item (two commas, or a comma at an end)";
    if (item == "none") {
      c = AugmentConfig{};
      for (const auto& f : kFields) c.*f.field = 0.0f;
    } else if (item == "default") {
      c = default_augment();
    } else {
      const std::size_t eq = item.find('=');
      const std::string_view key = trim(item.substr(0, eq));
      std::size_t index = kFieldCount;
      for (std::size_t i = 0; i < kFieldCount; ++i) {
        if (key == kFields[i].key) index = i;
      }
      if (index == kFieldCount) {
        return quoted + "unknown key \"" + std::string(key) + "\" (known: " + known_keys() + ")";
      }
      if (eq == std::string_view::npos) {
        return quoted + "\"" + std::string(key) + "\" has no value (write " + std::string(key) +
               "=0.5)";
      }
      if (given[index]) return quoted + "\"" + std::string(key) + "\" is given twice";
      given[index] = true;
      const std::string_view value = trim(item.substr(eq + 1));
      float v = 0.0f;
      const auto r = std::from_chars(value.data(), value.data() + value.size(), v);
      if (value.empty() || r.ec != std::errc{} || r.ptr != value.data() + value.size() ||
          !std::isfinite(v)) {
        return quoted + std::string(key) + "=" + std::string(value) + " is not a number";
      }
      const FieldSpec& f = kFields[index];
      if (!(v >= f.lo && v <= f.hi)) {
        return quoted + std::string(key) + "=" + std::string(value) + " is out of range [" +
               format_float(f.lo) + ", " + format_float(f.hi) + "]";
      }
      c.*f.field = v;
    }
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  out = c;
  return std::nullopt;
}

std::string describe(const AugmentConfig& c) {
  if (!c.any()) return "none";
  std::string s;
  for (const auto& f : kFields) {
    const float v = c.*f.field;
    if (v == 0.0f && f.field != &AugmentConfig::flip) continue;
    if (!s.empty()) s += ',';
    s += f.key;
    s += '=';
    s += format_float(v);
  }
  return s;
}

AugmentParams draw_augment(const AugmentConfig& c, nn::Rng& rng, bool mirror_ok) {
  AugmentParams p;
  if (mirror_ok && c.flip > 0.0f) p.flip = rng.uniform01() < c.flip;
  if (c.channel_shuffle > 0.0f && rng.uniform01() < c.channel_shuffle) {
    static constexpr std::uint8_t kPermutations[5][3] = {
        {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    const auto& chosen = kPermutations[rng.next() % 5];
    p.permutation = {chosen[0], chosen[1], chosen[2]};
  }
  if (c.saturation > 0.0f) p.saturation = 1.0f + rng.uniform(c.saturation);
  if (c.hue > 0.0f) p.hue = rng.uniform(c.hue) * std::numbers::pi_v<float>;
  if (c.grayscale > 0.0f) p.grayscale = rng.uniform01() < c.grayscale;
  if (c.contrast > 0.0f) p.contrast = 1.0f + rng.uniform(c.contrast);
  if (c.brightness > 0.0f) p.brightness = rng.uniform(c.brightness);
  if (c.gamma > 0.0f) p.gamma = std::exp(rng.uniform(c.gamma));
  p.noise = c.noise;
  return p;
}

void apply_augment(const AugmentParams& p, nn::Rng& rng, int w, int h,
                   std::span<const std::uint8_t> in, std::span<std::uint8_t> out) {
  check_image(w, h, in.size(), out.size());
  if (partly_overlap(in.data(), in.size(), out.data(), out.size())) {
    throw std::invalid_argument("augment: input and output images partly overlap");
  }
  ColourStage s;
  const Mat3 m = uses_matrix(p) ? colour_matrix(p) : kIdentity;
  const float mean = p.contrast != 1.0f ? mean_luminance(m, in) : 0.0f;
  s.affine = uses_matrix(p) || p.contrast != 1.0f || p.brightness != 0.0f;
  for (int i = 0; i < 9; ++i) s.a[i] = p.contrast * m[i];
  s.offset = 255.0f * ((1.0f - p.contrast) * mean + p.brightness);
  s.gamma = p.gamma != 1.0f;
  if (s.gamma) {
    const auto& logs = log_levels();
    for (int v = 0; v < 256; ++v) s.gamma_lut[v] = 255.0f * std::exp(p.gamma * logs[v]);
  }
  s.noise_scale = p.noise * 255.0f * kNibbleSumInvSd;

  const std::uint8_t* src = in.data();
  if (p.flip) {
    mirror_rows(in.data(), out.data(), w, h);
    src = out.data();
  }
  if (!s.affine && !s.gamma && s.noise_scale <= 0.0f) {
    if (src != out.data()) std::memcpy(out.data(), src, in.size());
    return;
  }
  const std::size_t pixels = in.size() / 3;
  for (std::size_t at = 0; at < pixels; at += kChunk) {
    const int n = static_cast<int>(std::min<std::size_t>(kChunk, pixels - at));
    colour_chunk(s, rng, src + 3 * at, out.data() + 3 * at, n);
  }
}

void mirror_cells(std::span<const float> in, std::span<float> out) {
  if (in.size() != out.size()) {
    throw std::invalid_argument("mirror_cells: " + std::to_string(in.size()) + " cells in, " +
                                std::to_string(out.size()) + " out");
  }
  if (partly_overlap(in.data(), in.size_bytes(), out.data(), out.size_bytes())) {
    throw std::invalid_argument("mirror_cells: input and output partly overlap");
  }
  const std::size_t d = in.size();
  for (std::size_t t = 0; t <= d / 2 && t < d; ++t) {
    const std::size_t u = (d - t) % d;
    const float a = in[t];
    const float b = in[u];
    out[t] = b;
    out[u] = a;
  }
}

void augment(const AugmentConfig& c, nn::Rng& rng, int w, int h, std::span<const std::uint8_t> in,
             std::span<std::uint8_t> out, std::span<const float> in_cells,
             std::span<float> out_cells, bool mirror_ok) {
  if (auto error = validate(c)) throw std::invalid_argument(*error);
  check_image(w, h, in.size(), out.size());
  if (in_cells.size() != out_cells.size()) {
    throw std::invalid_argument("augment: " + std::to_string(in_cells.size()) + " cells in, " +
                                std::to_string(out_cells.size()) + " out");
  }
  if (partly_overlap(in_cells.data(), in_cells.size_bytes(), out_cells.data(),
                     out_cells.size_bytes())) {
    throw std::invalid_argument("augment: input and output cells partly overlap");
  }
  if (partly_overlap(in.data(), in.size(), out.data(), out.size())) {
    throw std::invalid_argument("augment: input and output images partly overlap");
  }
  const AugmentParams p = draw_augment(c, rng, mirror_ok);
  apply_augment(p, rng, w, h, in, out);
  if (p.flip) {
    mirror_cells(in_cells, out_cells);
  } else if (out_cells.data() != in_cells.data()) {
    std::copy(in_cells.begin(), in_cells.end(), out_cells.begin());
  }
}

}  // namespace bcnav::fw::learn
