// Random training worlds (world_generator.hpp): a plan from world_layouts.cpp, textures,
// lights and spawns drawn here, written as a format-1 world file, loaded back with the real
// loader and checked against the world rules; a refused candidate is drawn again from the next
// sub-seed. Integer draws and integer-valued text only, so a seed gives the same bytes
// everywhere.
#include "sim_backend/world/world_generator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "sim_backend/world/generator_rng.hpp"
#include "sim_backend/world/world_layouts.hpp"
#include "sim_backend/world/world_loader.hpp"
#include "sim_backend/world/world_rules.hpp"

namespace bcnav::sim {

namespace {

using worldgen::Layout;

constexpr const char* kLayoutNames[kLayoutKindCount] = {
    "room", "l_shape", "t_shape", "u_shape", "corridors", "partitions", "hall"};

constexpr double kMinGapM = 2.0;
constexpr double kSpawnClearanceM = 0.9;
constexpr double kSpawnDrawClearanceM = 0.95;  // spawns are drawn with a margin on the rule
constexpr double kSpawnSeparationM = 1.5;
constexpr double kRobotFreeM = 0.3;  // a floor cell the 0.25 m robot disk fits on, with margin
constexpr int kCellCm = 10;
constexpr int kMinSpawns = 4;
constexpr int kMaxSpawns = 6;

const TextureKind kKinds[] = {TextureKind::kSolid,    TextureKind::kBricks, TextureKind::kPlaster,
                              TextureKind::kPlanks,   TextureKind::kTiles,  TextureKind::kStripes,
                              TextureKind::kCheckers, TextureKind::kNoise};

// ---------------------------------------------------------------------------------------------
// Text: every number in the file is an integer count of hundredths or tenths, written exactly.

// `value` hundredths as a decimal: 1230 -> "12.3", -5 -> "-0.05", 200 -> "2".
std::string hundredths(long value) {
  const long a = std::labs(value);
  std::string s = (value < 0 ? "-" : "") + std::to_string(a / 100);
  const long f = a % 100;
  if (f != 0) {
    s += '.';
    s += static_cast<char>('0' + f / 10);
    if (f % 10 != 0) s += static_cast<char>('0' + f % 10);
  }
  return s;
}

std::string color_text(const cv::Vec3b& c) {
  return "[" + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " + std::to_string(c[2]) +
         "]";
}

// ---------------------------------------------------------------------------------------------
// Colours and textures

cv::Vec3b rgb(int r, int g, int b) {
  return {static_cast<std::uint8_t>(std::clamp(r, 0, 255)),
          static_cast<std::uint8_t>(std::clamp(g, 0, 255)),
          static_cast<std::uint8_t>(std::clamp(b, 0, 255))};
}

// Hue h in [0, 1536) (six sectors of 256), saturation and value in [0, 255], integer maths.
cv::Vec3b hsv(int h, int s, int v) {
  const int sector = h / 256;
  const int f = h % 256;
  const int p = v * (255 - s) / 255;
  const int q = v * (255 * 255 - s * f) / (255 * 255);
  const int t = v * (255 * 255 - s * (255 - f)) / (255 * 255);
  switch (sector) {
    case 0:
      return rgb(v, t, p);
    case 1:
      return rgb(q, v, p);
    case 2:
      return rgb(p, v, t);
    case 3:
      return rgb(p, q, v);
    case 4:
      return rgb(t, p, v);
    default:
      return rgb(v, p, q);
  }
}

class TextureDrawer {
 public:
  TextureDrawer(GeneratorRng& rng, const GeneratorConfig& config) : rng_(rng), config_(config) {}

  // A colour anywhere in the space: any hue, a third of them grey, dark to light.
  cv::Vec3b color() {
    for (int t = 0; t < 200; ++t) {
      const int s = rng_.chance(30) ? rng_.range(0, 25) : rng_.range(26, 255);
      const cv::Vec3b c = hsv(rng_.range(0, 1535), s, rng_.range(6, 252));
      if (!avoided(c)) return c;
    }
    throw std::invalid_argument("world generator: no colour far enough from the " +
                                std::to_string(config_.avoid_colors.size()) +
                                " colours to avoid (tolerance " +
                                std::to_string(config_.avoid_color_tolerance) + ")");
  }

  // A second colour for a pattern: unrelated, or the first one lighter or darker.
  cv::Vec3b companion(const cv::Vec3b& base) {
    if (rng_.chance(45)) return color();
    const int target = rng_.chance(50) ? 0 : 255;
    const int t = rng_.range(30, 80);
    const auto mix = [&](int c) { return c + (target - c) * t / 100; };
    const cv::Vec3b c = rgb(mix(base[0]), mix(base[1]), mix(base[2]));
    return avoided(c) ? color() : c;
  }

  TextureSpec texture(TextureKind kind) {
    TextureSpec spec;
    spec.kind = kind;
    const cv::Vec3b first = color();
    spec.colors.push_back(first);
    switch (kind) {
      case TextureKind::kSolid:
        break;
      case TextureKind::kBricks:
      case TextureKind::kTiles:
        spec.colors.push_back(companion(first));  // mortar or grout
        if (rng_.chance(40)) spec.colors.push_back(companion(first));
        break;
      case TextureKind::kPlaster:
      case TextureKind::kPlanks:
        if (rng_.chance(50)) spec.colors.push_back(companion(first));
        break;
      case TextureKind::kStripes: {
        const int n = rng_.chance(70) ? rng_.range(2, 3) : rng_.range(4, 8);
        while (static_cast<int>(spec.colors.size()) < n) spec.colors.push_back(companion(first));
        break;
      }
      case TextureKind::kCheckers:
      case TextureKind::kNoise:
      case TextureKind::kImage:
        spec.colors.push_back(companion(first));
        break;
    }
    tile_dm_.push_back(rng_.range(3, 30));  // 0.3 to 3 m
    spec.tile_m = tile_dm_.back() / 10.0;
    spec.seed = rng_.u32();
    return spec;
  }

  TextureSpec any_texture() { return texture(kKinds[rng_.range(0, 7)]); }

  // The tile sizes drawn, in decimetres, in the order of texture().
  const std::vector<int>& tile_dm() const { return tile_dm_; }

 private:
  bool avoided(const cv::Vec3b& c) const {
    const int tol = config_.avoid_color_tolerance;
    for (const cv::Vec3b& a : config_.avoid_colors) {
      if (std::abs(c[0] - a[0]) <= tol && std::abs(c[1] - a[1]) <= tol &&
          std::abs(c[2] - a[2]) <= tol) {
        return true;
      }
    }
    return false;
  }

  GeneratorRng& rng_;
  const GeneratorConfig& config_;
  std::vector<int> tile_dm_;
};

// Which drawn texture each surface shows.
struct Dressing {
  std::vector<TextureSpec> drawn;
  std::vector<int> drawn_tile_dm;
  int floor = 0;
  int ceiling = 0;
  std::vector<int> walls, pillars, crates;
};

Dressing dress(const Layout& l, GeneratorRng& rng, const GeneratorConfig& config) {
  TextureDrawer draw(rng, config);
  Dressing d;
  const auto add = [&](TextureSpec s) {
    d.drawn.push_back(std::move(s));
    return static_cast<int>(d.drawn.size()) - 1;
  };
  d.floor = add(draw.any_texture());
  d.ceiling = add(draw.any_texture());
  std::vector<int> palette;
  const int n = rng.range(2, 7);
  for (int i = 0; i < n; ++i) palette.push_back(add(draw.any_texture()));
  // One texture for everything, one per wall, or one per outline and partition.
  const int mode = rng.range(0, 9);
  std::vector<int> per_group;
  for (int g = 0; g < l.groups; ++g) per_group.push_back(rng.pick(palette));
  for (const worldgen::WallPiece& w : l.walls) {
    d.walls.push_back(mode == 0 ? palette[0] : mode <= 5 ? rng.pick(palette) : per_group[w.group]);
  }
  std::vector<int> obstacle_pool = palette;
  if (rng.chance(50)) {
    obstacle_pool.clear();
    const int m = rng.range(1, 3);
    for (int i = 0; i < m; ++i) obstacle_pool.push_back(add(draw.any_texture()));
  }
  for (std::size_t i = 0; i < l.pillars.size(); ++i) d.pillars.push_back(rng.pick(obstacle_pool));
  for (std::size_t i = 0; i < l.crates.size(); ++i) d.crates.push_back(rng.pick(obstacle_pool));
  d.drawn_tile_dm = draw.tile_dm();
  return d;
}

// ---------------------------------------------------------------------------------------------
// The floor: which 10 cm cells the robot fits on, and whether they are one piece.

struct FreeFloor {
  std::vector<worldgen::Point> cells;  // centres (cm) of the cells the robot fits on
  std::vector<double> clearance_m;     // per cell
  int pieces = 0;                      // 4-connected pieces among them
};

FreeFloor free_floor(const Layout& l) {
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -(1 << 30), y1 = -(1 << 30);
  for (const worldgen::Point& p : l.room) {
    x0 = std::min(x0, p.x);
    y0 = std::min(y0, p.y);
    x1 = std::max(x1, p.x);
    y1 = std::max(y1, p.y);
  }
  const int nx = (x1 - x0) / kCellCm;
  const int ny = (y1 - y0) / kCellCm;
  std::vector<int> index(static_cast<std::size_t>(nx * ny), -1);
  FreeFloor f;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const worldgen::Point c{x0 + i * kCellCm + kCellCm / 2, y0 + j * kCellCm + kCellCm / 2};
      const double x = c.x / 100.0, y = c.y / 100.0;
      if (!worldgen::on_floor(l, x, y)) continue;
      const double clear = worldgen::clearance_m(l, x, y);
      if (clear < kRobotFreeM) continue;
      index[static_cast<std::size_t>(j * nx + i)] = static_cast<int>(f.cells.size());
      f.cells.push_back(c);
      f.clearance_m.push_back(clear);
    }
  }
  std::vector<char> seen(f.cells.size(), 0);
  std::vector<int> stack;
  for (std::size_t start = 0; start < f.cells.size(); ++start) {
    if (seen[start]) continue;
    ++f.pieces;
    seen[start] = 1;
    stack.push_back(static_cast<int>(start));
    while (!stack.empty()) {
      const worldgen::Point c = f.cells[static_cast<std::size_t>(stack.back())];
      stack.pop_back();
      const int i = (c.x - x0) / kCellCm, j = (c.y - y0) / kCellCm;
      const int ni[4] = {i - 1, i + 1, i, i};
      const int nj[4] = {j, j, j - 1, j + 1};
      for (int k = 0; k < 4; ++k) {
        if (ni[k] < 0 || nj[k] < 0 || ni[k] >= nx || nj[k] >= ny) continue;
        const int n = index[static_cast<std::size_t>(nj[k] * nx + ni[k])];
        if (n >= 0 && !seen[static_cast<std::size_t>(n)]) {
          seen[static_cast<std::size_t>(n)] = 1;
          stack.push_back(n);
        }
      }
    }
  }
  return f;
}

struct SpawnPose {
  worldgen::Point at;
  int yaw_deg = 0;
};

struct LightDraw {
  worldgen::Point at;
  int below_ceiling_cm = 15;
  int intensity_tenths = 40;
  std::array<int, 3> color_hundredths{100, 100, 100};
};

// ---------------------------------------------------------------------------------------------
// One candidate

struct Candidate {
  std::string yaml;
  std::string refusal;  // why it was not even written, else ""
};

const char* layout_title(LayoutKind k) {
  switch (k) {
    case LayoutKind::kRoom:
      return "Room";
    case LayoutKind::kLShape:
      return "L-shaped room";
    case LayoutKind::kTShape:
      return "T-shaped room";
    case LayoutKind::kUShape:
      return "U-shaped room";
    case LayoutKind::kCorridors:
      return "Corridors";
    case LayoutKind::kPartitions:
      return "Room with partitions";
    case LayoutKind::kHall:
      return "Hall";
  }
  return "World";
}

std::string plural(std::size_t n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

Candidate draw_candidate(const GeneratorConfig& config, LayoutKind kind, GeneratorRng& rng,
                         const std::string& name, std::uint64_t seed, int attempt) {
  Candidate out;
  const Layout l = worldgen::make_layout(kind, rng);
  const int ceiling_cm = rng.range(24, 30) * 10;
  const Dressing d = dress(l, rng, config);

  const FreeFloor floor = free_floor(l);
  if (floor.cells.empty()) {
    out.refusal = "no free floor";
    return out;
  }
  if (floor.pieces != 1) {
    out.refusal = "the free floor is in " + std::to_string(floor.pieces) + " pieces";
    return out;
  }
  std::vector<std::size_t> roomy;
  for (std::size_t i = 0; i < floor.cells.size(); ++i) {
    if (floor.clearance_m[i] >= kSpawnDrawClearanceM) roomy.push_back(i);
  }
  std::vector<SpawnPose> spawns;
  const int wanted = rng.range(kMinSpawns, kMaxSpawns);
  for (int t = 0; t < 400 && !roomy.empty() && static_cast<int>(spawns.size()) < wanted; ++t) {
    const worldgen::Point c = floor.cells[rng.pick(roomy)];
    bool apart = true;
    for (const SpawnPose& s : spawns) {
      const double dx = (c.x - s.at.x) / 100.0, dy = (c.y - s.at.y) / 100.0;
      if (dx * dx + dy * dy < kSpawnSeparationM * kSpawnSeparationM) apart = false;
    }
    if (apart) spawns.push_back({c, rng.range(-179, 180)});
  }
  if (static_cast<int>(spawns.size()) < kMinSpawns) {
    out.refusal = "only " + std::to_string(spawns.size()) + " spawn poses with " +
                  hundredths(static_cast<long>(kSpawnDrawClearanceM * 100)) + " m clearance";
    return out;
  }
  std::vector<LightDraw> lights(static_cast<std::size_t>(rng.range(1, 6)));
  for (LightDraw& light : lights) {
    light.at = floor.cells[static_cast<std::size_t>(
        rng.range(0, static_cast<int>(floor.cells.size()) - 1))];
    light.below_ceiling_cm = rng.range(10, 30);
    light.intensity_tenths = rng.range(15, 80);
    for (int& c : light.color_hundredths) c = rng.range(85, 100);
  }
  const int ambient = rng.range(15, 60);
  std::array<int, 3> ambient_rgb{};
  for (int& a : ambient_rgb) a = std::clamp(ambient + rng.range(-3, 3), 15, 60);

  // The textures the surfaces use, in the order of first use, named after their kind.
  std::vector<int> emitted_of(d.drawn.size(), -1);
  std::vector<int> emitted;
  const auto use = [&](int drawn) {
    if (emitted_of[static_cast<std::size_t>(drawn)] < 0) {
      emitted_of[static_cast<std::size_t>(drawn)] = static_cast<int>(emitted.size());
      emitted.push_back(drawn);
    }
  };
  use(d.floor);
  use(d.ceiling);
  for (int t : d.walls) use(t);
  for (int t : d.crates) use(t);
  for (int t : d.pillars) use(t);
  const auto tex_name = [&](int drawn) {
    const int e = emitted_of[static_cast<std::size_t>(drawn)];
    return std::string(to_string(d.drawn[static_cast<std::size_t>(drawn)].kind)) + "_" +
           std::to_string(e);
  };

  int w_cm = 0, h_cm = 0;
  for (const worldgen::Point& p : l.room) {
    w_cm = std::max(w_cm, p.x);
    h_cm = std::max(h_cm, p.y);
  }
  const std::string ceiling = hundredths(ceiling_cm);
  std::string y;
  y.reserve(8192);
  y += "# Generated training world (bcnav-world generate, docs/world-format.md \"Generated "
       "worlds\"):\n# layout " +
       std::string(kLayoutNames[static_cast<int>(kind)]) + ", seed " + std::to_string(seed) +
       ", attempt " + std::to_string(attempt) + ".\n";
  y += "bcnav_world: 1\n";
  y += "name: " + name + "\n";
  std::string what =
      std::string(layout_title(kind)) + ", " + hundredths(w_cm) + " m x " + hundredths(h_cm) + " m";
  if (l.partitions > 0) what += ", " + plural(static_cast<std::size_t>(l.partitions), "partition");
  if (kind == LayoutKind::kCorridors) what += ", " + plural(l.holes.size(), "block");
  if (!l.pillars.empty()) what += ", " + plural(l.pillars.size(), "pillar");
  if (!l.crates.empty()) what += ", " + plural(l.crates.size(), "crate");
  y += "description: \"" + what + "\"\n";
  y += "role: train\n";
  y += "ceiling_height: " + ceiling + "\n\n";
  y += "textures:\n";
  for (int drawn : emitted) {
    const TextureSpec& s = d.drawn[static_cast<std::size_t>(drawn)];
    y += "  " + tex_name(drawn) + ": {kind: " + to_string(s.kind) + ", colors: [";
    for (std::size_t c = 0; c < s.colors.size(); ++c) {
      y += (c ? ", " : "") + color_text(s.colors[c]);
    }
    y += "], tile: " + hundredths(d.drawn_tile_dm[static_cast<std::size_t>(drawn)] * 10) +
         ", seed: " + std::to_string(s.seed) + "}\n";
  }
  y += "\nfloor: " + tex_name(d.floor) + "\nceiling: " + tex_name(d.ceiling) + "\n\nwalls:\n";
  for (std::size_t i = 0; i < l.walls.size(); ++i) {
    const worldgen::WallPiece& w = l.walls[i];
    y += "  - {from: [" + hundredths(w.a.x) + ", " + hundredths(w.a.y) + "], to: [" +
         hundredths(w.b.x) + ", " + hundredths(w.b.y) + "], height: " + ceiling +
         ", texture: " + tex_name(d.walls[i]) + "}\n";
  }
  if (!l.crates.empty()) {
    y += "\nboxes:\n";
    for (std::size_t i = 0; i < l.crates.size(); ++i) {
      const worldgen::Crate& c = l.crates[i];
      y += "  - {center: [" + hundredths(c.center.x) + ", " + hundredths(c.center.y) +
           "], size: [" + hundredths(c.size_x_cm) + ", " + hundredths(c.size_y_cm) +
           "], yaw_deg: " + std::to_string(c.yaw_deg) + ", height: " + hundredths(c.height_cm) +
           ", texture: " + tex_name(d.crates[i]) + "}\n";
    }
  }
  if (!l.pillars.empty()) {
    y += "\ncylinders:\n";
    for (std::size_t i = 0; i < l.pillars.size(); ++i) {
      const worldgen::Pillar& p = l.pillars[i];
      y += "  - {center: [" + hundredths(p.center.x) + ", " + hundredths(p.center.y) +
           "], radius: " + hundredths(p.radius_cm) +
           ", height: " + (p.full_height ? ceiling : hundredths(p.height_cm)) +
           ", texture: " + tex_name(d.pillars[i]) + "}\n";
    }
  }
  y += "\nlights:\n  ambient: [" + hundredths(ambient_rgb[0]) + ", " + hundredths(ambient_rgb[1]) +
       ", " + hundredths(ambient_rgb[2]) + "]\n  points:\n";
  for (const LightDraw& light : lights) {
    y += "    - {position: [" + hundredths(light.at.x) + ", " + hundredths(light.at.y) + ", " +
         hundredths(ceiling_cm - light.below_ceiling_cm) +
         "], intensity: " + hundredths(light.intensity_tenths * 10) + ", color: [" +
         hundredths(light.color_hundredths[0]) + ", " + hundredths(light.color_hundredths[1]) +
         ", " + hundredths(light.color_hundredths[2]) + "]}\n";
  }
  y += "\nspawns:\n";
  for (const SpawnPose& s : spawns) {
    y += "  - {x: " + hundredths(s.at.x) + ", y: " + hundredths(s.at.y) +
         ", yaw_deg: " + std::to_string(s.yaw_deg) + "}\n";
  }
  out.yaml = std::move(y);
  return out;
}

bool valid_name(const std::string& name) {
  if (name.empty()) return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

}  // namespace

const char* to_string(LayoutKind kind) {
  const int k = static_cast<int>(kind);
  return k >= 0 && k < kLayoutKindCount ? kLayoutNames[k] : "unknown";
}

bool layout_kind_from_string(std::string_view name, LayoutKind& kind) {
  for (int k = 0; k < kLayoutKindCount; ++k) {
    if (name == kLayoutNames[k]) {
      kind = static_cast<LayoutKind>(k);
      return true;
    }
  }
  return false;
}

GeneratedWorld generate_world(const GeneratorConfig& config, std::uint64_t seed,
                              const std::string& name) {
  if (!valid_name(name)) {
    throw std::invalid_argument("world generator: bad world name '" + name +
                                "' (letters, digits, '_', '-' and '.' only)");
  }
  if (config.max_attempts < 1) {
    throw std::invalid_argument("world generator: max_attempts must be at least 1, got " +
                                std::to_string(config.max_attempts));
  }
  if (config.avoid_color_tolerance < 0 || config.avoid_color_tolerance > 64) {
    throw std::invalid_argument("world generator: avoid_color_tolerance must be 0 to 64, got " +
                                std::to_string(config.avoid_color_tolerance));
  }
  std::vector<LayoutKind> kinds = config.layouts;
  if (kinds.empty()) {
    for (int k = 0; k < kLayoutKindCount; ++k) kinds.push_back(static_cast<LayoutKind>(k));
  }
  std::string last;
  for (int attempt = 0; attempt < config.max_attempts; ++attempt) {
    GeneratorRng rng(mix_seeds(seed, static_cast<std::uint64_t>(attempt)));
    const LayoutKind kind = rng.pick(kinds);
    const Candidate c = draw_candidate(config, kind, rng, name, seed, attempt);
    if (!c.refusal.empty()) {
      last = std::string(to_string(kind)) + ": " + c.refusal;
      continue;
    }
    try {
      World w = load_world_string(c.yaml, name + ".yaml", "");
      const std::string why = check_world_rules(w, kMinGapM, kSpawnClearanceM);
      if (!why.empty()) {
        last = std::string(to_string(kind)) + ": " + why;
        continue;
      }
      return {c.yaml, std::move(w), kind, attempt + 1};
    } catch (const WorldError& e) {
      last = std::string(to_string(kind)) + ": the loader refused it: " + e.what();
    }
  }
  throw std::runtime_error("world generator: no valid world for seed " + std::to_string(seed) +
                           " in " + std::to_string(config.max_attempts) +
                           " attempts; the last was refused: " + last);
}

std::string generate_world_yaml(const GeneratorConfig& config, std::uint64_t seed,
                                std::string name) {
  return generate_world(config, seed, name).yaml;
}

std::uint64_t generated_world_seed(std::uint64_t set_seed, int index) {
  return mix_seeds(set_seed, 0x5EED0000ULL + static_cast<std::uint64_t>(index));
}

std::string generated_world_name(const std::string& prefix, std::uint64_t set_seed, int index) {
  return prefix + "_" + std::to_string(set_seed) + "_" + std::to_string(index);
}

std::vector<cv::Vec3b> texture_colors(const std::vector<World>& worlds) {
  std::vector<cv::Vec3b> colors;
  for (const World& w : worlds) {
    for (const Texture& t : w.textures) {
      for (const cv::Vec3b& c : t.spec().colors) {
        if (std::find(colors.begin(), colors.end(), c) == colors.end()) colors.push_back(c);
      }
    }
  }
  return colors;
}

}  // namespace bcnav::sim
