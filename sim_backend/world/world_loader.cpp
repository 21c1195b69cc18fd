// World files: YAML (yaml-cpp) in the format of docs/world-format.md, read strictly. Every
// error names the file, the 1-based line the problem is on, and what is wrong. This file is
// the world schema; reading a field of a type, and failing on it, is world/yaml_fields.hpp's.
#include "sim_backend/world/world_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <utility>

#include "sim_backend/world/outline.hpp"
#include "sim_backend/world/yaml_fields.hpp"

namespace bcnav::sim {

namespace {

namespace fs = std::filesystem;

constexpr double kMinLength = 1e-3;  // metres: shorter walls, sizes and radii are refused
constexpr double kDefaultRobotRadius = 0.25;
constexpr std::size_t kMaxLights = 8;

// The ranges of every number and count (docs/world-format.md, "Ranges"). A world is a building
// a robot of a few decimetres drives in: it lies within 1 km of the origin, under a ceiling of
// at most 100 m. Within these, every quantity the sensors derive stays finite (a texture
// coordinate of at most 10^6 tiles, light levels far from float overflow), and a camera frame
// costs at most about 10^4 crossings per column.
constexpr double kMaxCoordinate = 1000.0;     // |x| and |y| of every point, metres
constexpr double kMaxCeiling = 100.0;         // ceiling_height (so every height), metres
constexpr double kMaxRobotRadius = 10.0;      // metres
constexpr double kMaxBoxSide = 1000.0;        // metres
constexpr double kMaxCylinderRadius = 500.0;  // metres
constexpr double kMaxTile = 1000.0;           // metres
constexpr double kMaxYawDeg = 360.0;          // |yaw_deg|
constexpr double kMaxLightLevel = 10.0;       // ambient and colour channels (1: white)
constexpr double kMaxIntensity = 1e4;         // a point light's irradiance at 1 m
constexpr std::size_t kMaxSurfaces = 10000;   // walls (polygon edges) + boxes + cylinders
constexpr std::size_t kMaxTextures = 64;
constexpr std::size_t kMaxSpawns = 1000;
constexpr double kPi = 3.14159265358979323846;

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

bool has_suffix(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// What each surface id was written as, for spawn errors.
std::string surface_name(const World& w, std::uint32_t id) {
  if (id < w.walls.size()) {
    return "a wall (line " + std::to_string(w.walls[id].source.line) + ")";
  }
  id -= static_cast<std::uint32_t>(w.walls.size());
  if (id < w.boxes.size()) {
    return "a box (line " + std::to_string(w.boxes[id].source.line) + ")";
  }
  id -= static_cast<std::uint32_t>(w.boxes.size());
  return "a cylinder (line " + std::to_string(w.cylinders[id].source.line) + ")";
}

class Loader {
 public:
  Loader(std::string file, std::string base_dir)
      : r_(std::move(file)), base_dir_(std::move(base_dir)) {}

  World load(const std::string& text) {
    const YamlField top = r_.document(text);
    if (top.node.IsNull()) {
      r_.fail(1, "empty world file (it starts with 'bcnav_world: 1')");
    }
    if (!top.node.IsMap()) {
      r_.fail(top, "a world file is a map of keys, got " + describe_yaml(top.node));
    }
    check_version(top);

    const YamlReader::Map m(
        r_, top,
        {"bcnav_world", "name", "description", "role", "ceiling_height", "robot_radius", "textures",
         "floor", "ceiling", "walls", "boxes", "cylinders", "lights", "spawns"});
    World w;
    w.format_version = kWorldFormatVersion;
    w.name = r_.string(m.need("name"));
    if (w.name.empty()) {
      r_.fail(m.need("name"), "the world needs a name");
    }
    if (auto f = m.get("description")) {
      w.description = r_.string(*f);
    }
    {
      const YamlField f = m.need("role");
      const std::string role = r_.string(f);
      if (role != "train" && role != "test") {
        r_.fail(f, "role must be 'train' or 'test', got '" + role + "'");
      }
      w.test_world = role == "test";
    }
    if (auto f = m.get("ceiling_height")) {
      w.ceiling_height = length(*f, kMaxCeiling);
    }
    w.robot_radius = kDefaultRobotRadius;
    if (auto f = m.get("robot_radius")) {
      w.robot_radius = length(*f, kMaxRobotRadius);
    }

    read_textures(m.need("textures"), w);
    w.floor_texture = texture_ref(m.need("floor"));
    w.ceiling_texture = texture_ref(m.need("ceiling"));
    if (auto f = m.get("walls")) {
      read_walls(*f, w);
    }
    if (auto f = m.get("boxes")) {
      read_boxes(*f, w);
    }
    if (auto f = m.get("cylinders")) {
      read_cylinders(*f, w);
    }
    if (w.walls.empty() && w.boxes.empty() && w.cylinders.empty()) {
      r_.fail(top, "the world has no walls, boxes or cylinders");
    }
    if (auto f = m.get("lights")) {
      read_lights(*f, w);
    }
    if (!m.has("spawns")) {
      r_.fail(top, "no spawns: a world needs at least one spawn pose");
    }
    read_spawns(m.need("spawns"), w);
    check_spawns(w);
    return w;
  }

 private:
  // A length, size or radius: at least 1 mm, at most `max` metres.
  double length(const YamlField& f, double max) const {
    const double v = r_.number(f);
    const std::string range = "from " + format_number(kMinLength) + " to " + format_number(max) +
                              " m, got " + format_number(v);
    if (!(v >= kMinLength)) {
      r_.fail(f, "must be a positive number of metres (at least 1 mm): " + range);
    }
    if (!(v <= max)) {
      r_.fail(f, "must be " + range);
    }
    return v;
  }

  // A point [x, y] of the world: both within kMaxCoordinate of the origin.
  Eigen::Vector2d point(const YamlField& f) const {
    return r_.point(f, -kMaxCoordinate, kMaxCoordinate, " m");
  }

  // An angle in degrees, as radians.
  double yaw(const YamlField& f) const {
    return r_.number(f, -kMaxYawDeg, kMaxYawDeg, " deg") * kPi / 180.0;
  }

  // Room for `more` surfaces (walls, boxes, cylinders) in `w`, else a refusal at `f`.
  void need_room(const YamlField& f, const World& w, std::size_t more) const {
    const std::size_t n = w.walls.size() + w.boxes.size() + w.cylinders.size() + more;
    if (n > kMaxSurfaces) {
      r_.fail(f, "too many surfaces: a world has at most " + std::to_string(kMaxSurfaces) +
                     " walls (each polygon edge one), boxes and cylinders; this one would have " +
                     std::to_string(n));
    }
  }

  void check_version(const YamlField& top) {
    for (auto it = top.node.begin(); it != top.node.end(); ++it) {
      if (it->first.IsScalar() && it->first.Scalar() == "bcnav_world") {
        const YamlField f = yaml_entry("bcnav_world", it->first, it->second);
        const long v = r_.integer(f, 0, 1L << 30);
        if (v != kWorldFormatVersion) {
          r_.fail(f.line, "unknown format version " + std::to_string(v) +
                              " (this build reads version " + std::to_string(kWorldFormatVersion) +
                              ")");
        }
        return;
      }
    }
    r_.fail(top.line, "missing format version: a world file starts with 'bcnav_world: " +
                          std::to_string(kWorldFormatVersion) + "'");
  }

  void read_textures(const YamlField& f, World& w) {
    if (!f.node.IsMap() || f.node.size() == 0) {
      r_.fail(f,
              "expected a map from texture names to texture specs, got " + describe_yaml(f.node));
    }
    if (f.node.size() > kMaxTextures) {
      r_.fail(f, "at most " + std::to_string(kMaxTextures) + " textures, got " +
                     std::to_string(f.node.size()));
    }
    for (auto it = f.node.begin(); it != f.node.end(); ++it) {
      const int key_line = yaml_line(it->first);
      if (!it->first.IsScalar() || it->first.Scalar().empty()) {
        r_.fail(key_line, "textures: a texture name must be a plain, non-empty name");
      }
      const std::string name = it->first.Scalar();
      if (const auto prev = texture_ids_.find(name); prev != texture_ids_.end()) {
        r_.fail(key_line, "textures: texture '" + name + "' defined twice (first on line " +
                              std::to_string(texture_lines_[prev->second]) + ")");
      }
      const YamlField tf = yaml_entry("textures." + name, it->first, it->second);
      const YamlReader::Map tm(r_, tf, {"kind", "colors", "tile", "seed", "file"});
      TextureSpec spec;
      spec.name = name;
      const YamlField kf = tm.need("kind");
      const std::string kind = r_.string(kf);
      if (!texture_kind_from_string(kind, spec.kind)) {
        std::vector<std::string> known;
        for (int k = 0; k <= static_cast<int>(TextureKind::kImage); ++k) {
          known.emplace_back(to_string(static_cast<TextureKind>(k)));
        }
        r_.fail(kf, "unknown texture kind '" + kind + "' (known: " + comma_separated(known) + ")");
      }
      if (auto cf = tm.get("colors")) {
        if (spec.kind == TextureKind::kImage) {
          r_.fail(*cf, "an image texture takes no colors");
        }
        for (const YamlField& e : r_.list(*cf)) {
          spec.colors.push_back(r_.color(e));
        }
      }
      if (auto sf = tm.get("tile")) {
        spec.tile_m = length(*sf, kMaxTile);
      }
      if (auto sf = tm.get("seed")) {
        spec.seed = static_cast<std::uint32_t>(r_.integer(*sf, 0, 0xffffffffL));
      }
      int error_line = tf.line;
      if (auto ff = tm.get("file")) {
        if (spec.kind != TextureKind::kImage) {
          r_.fail(*ff, "only an image texture takes a file (kind is '" + kind + "')");
        }
        const std::string file = r_.string(*ff);
        fs::path p(file);
        if (p.is_relative() && !base_dir_.empty()) {
          p = fs::path(base_dir_) / p;
        }
        spec.image_path = p.lexically_normal().string();
        std::error_code ec;
        if (!fs::is_regular_file(p, ec)) {
          r_.fail(*ff, "texture image file '" + file + "' not found (looked for '" +
                           spec.image_path + "')");
        }
        error_line = ff->line;
      } else if (spec.kind == TextureKind::kImage) {
        r_.fail(tf, "an image texture needs 'file'");
      }
      if (spec.kind != TextureKind::kImage && !tm.has("colors")) {
        r_.fail(tf, "missing 'colors' for a texture of kind '" + kind + "'");
      }
      try {
        w.textures.push_back(make_texture(spec));
      } catch (const std::runtime_error& e) {
        r_.fail(error_line, e.what());
      }
      texture_ids_.emplace(name, static_cast<TextureId>(w.textures.size() - 1));
      texture_lines_.push_back(key_line);
    }
  }

  TextureId texture_ref(const YamlField& f) const {
    const std::string name = r_.string(f);
    const auto it = texture_ids_.find(name);
    if (it == texture_ids_.end()) {
      std::vector<std::string> defined;
      for (const auto& [n, id] : texture_ids_) {
        defined.push_back(n);
      }
      r_.fail(f, "undefined texture '" + name + "' (defined: " + comma_separated(defined) + ")");
    }
    return it->second;
  }

  double height(const YamlField& f, const World& w) const {
    const double h = length(f, kMaxCeiling);
    if (h > w.ceiling_height + 1e-9) {
      r_.fail(f, "height " + fmt(h) + " m is above the ceiling (" + fmt(w.ceiling_height) + " m)");
    }
    return h;
  }

  void read_walls(const YamlField& f, World& w) {
    for (const YamlField& e : r_.list(f)) {
      const YamlReader::Map m(r_, e, {"from", "to", "polygon", "closed", "height", "texture"});
      const double h = m.has("height") ? height(m.need("height"), w) : w.ceiling_height;
      const TextureId tex = texture_ref(m.need("texture"));
      if (m.has("polygon")) {
        if (m.has("from") || m.has("to")) {
          r_.fail(e, "a wall is either 'from'/'to' or 'polygon', not both");
        }
        const bool closed = m.has("closed") ? r_.boolean(m.need("closed")) : true;
        const YamlField pf = m.need("polygon");
        const std::vector<YamlField> pts = r_.list(pf);
        const std::size_t need = closed ? 3 : 2;
        if (pts.size() < need) {
          r_.fail(pf, std::string(closed ? "a closed" : "an open") + " polygon needs at least " +
                          std::to_string(need) + " points, got " + std::to_string(pts.size()));
        }
        const std::size_t edges = closed ? pts.size() : pts.size() - 1;
        need_room(pf, w, edges);
        std::vector<Eigen::Vector2d> p;
        for (const YamlField& pt : pts) {
          p.push_back(point(pt));
        }
        for (std::size_t i = 0; i < edges; ++i) {
          const std::size_t j = (i + 1) % p.size();
          const double len = (p[j] - p[i]).norm();
          if (len < kMinLength) {
            if (closed && j == 0) {
              r_.fail(pts[i],
                      "the closed polygon's last point repeats its first; leave it out (the "
                      "polygon closes itself) or set 'closed: false'");
            }
            r_.fail(pts[j], "zero-length wall: polygon points " + std::to_string(i) + " and " +
                                std::to_string(j) + " are " + fmt(len * 1000.0) +
                                " mm apart (at least 1 mm needed)");
          }
          w.walls.push_back({p[i], p[j], h, tex, SourceRef{pts[i].line}});
        }
      } else {
        if (m.has("closed")) {
          r_.fail(m.need("closed"), "'closed' applies to a polygon only");
        }
        if (!m.has("from") && !m.has("to")) {
          r_.fail(e, "a wall needs 'from' and 'to', or 'polygon'");
        }
        need_room(e, w, 1);
        const Eigen::Vector2d a = point(m.need("from"));
        const Eigen::Vector2d b = point(m.need("to"));
        const double len = (b - a).norm();
        if (len < kMinLength) {
          r_.fail(e, "zero-length wall: 'from' and 'to' are " + fmt(len * 1000.0) +
                         " mm apart (at least 1 mm needed)");
        }
        w.walls.push_back({a, b, h, tex, SourceRef{e.line}});
      }
    }
  }

  void read_boxes(const YamlField& f, World& w) {
    for (const YamlField& e : r_.list(f)) {
      const YamlReader::Map m(r_, e, {"center", "size", "yaw_deg", "height", "texture"});
      need_room(e, w, 1);
      Box b;
      b.center = point(m.need("center"));
      const YamlField sf = m.need("size");
      const auto size = r_.numbers(sf, 2);
      const std::string got = "from " + format_number(kMinLength) + " to " +
                              format_number(kMaxBoxSide) + " m, got [" + format_number(size[0]) +
                              ", " + format_number(size[1]) + "]";
      if (!(size[0] >= kMinLength && size[1] >= kMinLength)) {
        r_.fail(sf, "box sizes must be positive (at least 1 mm): " + got);
      }
      if (!(size[0] <= kMaxBoxSide && size[1] <= kMaxBoxSide)) {
        r_.fail(sf, "box sizes must be " + got);
      }
      b.size = {size[0], size[1]};
      if (auto yf = m.get("yaw_deg")) {
        b.yaw = yaw(*yf);
      }
      b.height = height(m.need("height"), w);
      b.texture = texture_ref(m.need("texture"));
      b.source.line = e.line;
      w.boxes.push_back(b);
    }
  }

  void read_cylinders(const YamlField& f, World& w) {
    for (const YamlField& e : r_.list(f)) {
      const YamlReader::Map m(r_, e, {"center", "radius", "height", "texture"});
      need_room(e, w, 1);
      Cylinder c;
      c.center = point(m.need("center"));
      c.radius = length(m.need("radius"), kMaxCylinderRadius);
      c.height = height(m.need("height"), w);
      c.texture = texture_ref(m.need("texture"));
      c.source.line = e.line;
      w.cylinders.push_back(c);
    }
  }

  void read_lights(const YamlField& f, World& w) {
    const YamlReader::Map m(r_, f, {"ambient", "points"});
    if (auto af = m.get("ambient")) {
      w.lighting.ambient = r_.vec3(*af, 0.0, kMaxLightLevel, "");
    }
    if (auto pf = m.get("points")) {
      const std::vector<YamlField> pts = r_.list(*pf);
      if (pts.size() > kMaxLights) {
        r_.fail(*pf, "at most " + std::to_string(kMaxLights) + " point lights, got " +
                         std::to_string(pts.size()));
      }
      for (const YamlField& e : pts) {
        const YamlReader::Map lm(r_, e, {"position", "intensity", "color"});
        PointLight l;
        const YamlField posf = lm.need("position");
        l.position = r_.vec3(posf, -kMaxCoordinate, kMaxCoordinate, " m");
        if (!(l.position.z() > 0.0 && l.position.z() <= w.ceiling_height)) {
          r_.fail(posf, "a light must hang above the floor and not above the ceiling (z in (0, " +
                            fmt(w.ceiling_height) + "]), got z = " + fmt(l.position.z()));
        }
        if (auto inf = lm.get("intensity")) {
          l.intensity = r_.number(*inf);
          if (!(l.intensity > 0.0 && l.intensity <= kMaxIntensity)) {
            r_.fail(*inf, "intensity must be positive, at most " + format_number(kMaxIntensity) +
                              ", got " + format_number(l.intensity));
          }
        }
        if (auto cf = lm.get("color")) {
          l.color = r_.vec3(*cf, 0.0, kMaxLightLevel, "");
        }
        w.lighting.lights.push_back(l);
      }
    }
  }

  void read_spawns(const YamlField& f, World& w) {
    const std::vector<YamlField> items = r_.list(f);
    if (items.empty()) {
      r_.fail(f, "no spawns: a world needs at least one spawn pose");
    }
    if (items.size() > kMaxSpawns) {
      r_.fail(f, "at most " + std::to_string(kMaxSpawns) + " spawns, got " +
                     std::to_string(items.size()));
    }
    for (const YamlField& e : items) {
      const YamlReader::Map m(r_, e, {"x", "y", "yaw_deg"});
      Pose2 p;
      p.x = r_.number(m.need("x"), -kMaxCoordinate, kMaxCoordinate, " m");
      p.y = r_.number(m.need("y"), -kMaxCoordinate, kMaxCoordinate, " m");
      if (auto yf = m.get("yaw_deg")) {
        p.yaw = yaw(*yf);
      }
      w.spawns.push_back(p);
      spawn_fields_.push_back(e);
    }
  }

  // Every spawn lies inside the world's bounds and keeps the robot disk clear of all geometry.
  void check_spawns(const World& w) const {
    const Outline outline = make_outline(w);
    const Eigen::Vector4d bb = w.bounds();
    const double r = w.robot_radius;
    for (std::size_t i = 0; i < w.spawns.size(); ++i) {
      const Pose2& s = w.spawns[i];
      const YamlField& f = spawn_fields_[i];
      const std::string where = "spawn at (" + fmt(s.x) + ", " + fmt(s.y) + ")";
      if (s.x < bb[0] || s.y < bb[1] || s.x > bb[2] || s.y > bb[3]) {
        r_.fail(f, where + " lies outside the world bounds [" + fmt(bb[0]) + ", " + fmt(bb[2]) +
                       "] x [" + fmt(bb[1]) + ", " + fmt(bb[3]) + "]");
      }
      const Eigen::Vector2d p(s.x, s.y);
      std::optional<Proximity> worst;
      for_each_within(outline, p, r, [&](const Proximity& q) {
        if (!worst || q.distance < worst->distance) {
          worst = q;
        }
      });
      if (worst) {
        r_.fail(f, where + ": the robot disk (radius " + fmt(r) + " m) overlaps " +
                       surface_name(w, worst->surface_id) + ", " + fmt(worst->distance) +
                       " m away");
      }
      for (std::size_t b = 0; b < w.boxes.size(); ++b) {
        const Box& box = w.boxes[b];
        const Eigen::Vector2d d = p - box.center;
        const double c = std::cos(box.yaw);
        const double sn = std::sin(box.yaw);
        const double lx = c * d.x() + sn * d.y();
        const double ly = -sn * d.x() + c * d.y();
        if (std::abs(lx) <= 0.5 * box.size.x() && std::abs(ly) <= 0.5 * box.size.y()) {
          r_.fail(f, where + " is inside " + surface_name(w, SurfaceIds::box(w, b)));
        }
      }
    }
  }

  YamlReader r_;
  std::string base_dir_;
  std::map<std::string, TextureId> texture_ids_;
  std::vector<int> texture_lines_;
  std::vector<YamlField> spawn_fields_;
};

}  // namespace

WorldError::WorldError(std::string file, int line, std::string reason)
    : std::runtime_error(line > 0 ? file + ":" + std::to_string(line) + ": " + reason
                                  : file + ": " + reason),
      file_(std::move(file)),
      line_(line),
      reason_(std::move(reason)) {}

World load_world_string(const std::string& yaml, const std::string& file_for_errors,
                        const std::string& base_dir) {
  try {
    return Loader(file_for_errors, base_dir).load(yaml);
  } catch (const YAML::Exception& e) {  // anything yaml-cpp throws that the loader did not turn
    throw WorldError(file_for_errors, e.mark.line >= 0 ? e.mark.line + 1 : 0,
                     std::string("YAML error: ") + e.msg);
  }
}

World load_world_file(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw WorldError(path, 0, "no such world file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw WorldError(path, 0, "cannot read the world file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    throw WorldError(path, 0, "cannot read the world file");
  }
  const fs::path parent = fs::path(path).parent_path();
  World w = load_world_string(text.str(), path, parent.empty() ? "." : parent.string());
  w.source_path = path;
  return w;
}

World load_world(const std::string& name_or_path) {
  const bool is_path = name_or_path.find('/') != std::string::npos ||
                       has_suffix(name_or_path, ".yaml") || has_suffix(name_or_path, ".yml");
  if (is_path) {
    return load_world_file(name_or_path);
  }
  const fs::path file = fs::path(worlds_dir()) / (name_or_path + ".yaml");
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    throw WorldError(name_or_path, 0,
                     "no built-in world of that name in '" + worlds_dir() +
                         "' (built-in worlds: " + comma_separated(builtin_world_names()) + ")");
  }
  return load_world_file(file.string());
}

std::string worlds_dir() {
  if (const char* env = std::getenv("BCNAV_WORLDS_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  return fs::path(BCNAV_WORLDS_DIR).lexically_normal().string();
}

std::vector<std::string> builtin_world_names() {
  std::vector<std::string> names;
  std::error_code ec;
  for (fs::directory_iterator it(worlds_dir(), ec), end; !ec && it != end; it.increment(ec)) {
    const fs::path& p = it->path();
    if (p.extension() == ".yaml" && it->is_regular_file(ec)) {
      names.push_back(p.stem().string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace bcnav::sim
