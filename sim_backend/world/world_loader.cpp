// World files: YAML (yaml-cpp) in the format of docs/world-format.md, read strictly. Every
// error names the file, the 1-based line the problem is on, and what is wrong.
#include "world/world_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <optional>
#include <sstream>
#include <utility>

#include "world/outline.hpp"

namespace bcnav::sim {

namespace {

namespace fs = std::filesystem;

constexpr double kMinLength = 1e-3;  // metres: shorter walls, sizes and radii are refused
constexpr double kDefaultRobotRadius = 0.25;
constexpr std::size_t kMaxLights = 8;
constexpr double kPi = 3.14159265358979323846;

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) {
    if (!out.empty()) {
      out += ", ";
    }
    out += s;
  }
  return out;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) {
    row[j] = j;
  }
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0U : 1U)});
      diag = up;
    }
  }
  return row[b.size()];
}

int node_line(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

// A value in the file: the node, a path naming it in messages ("walls[2].height"), and the
// line to report (the key's line when the value is empty).
struct Field {
  std::string path;
  YAML::Node node;
  int line = 0;
};

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(int line, const std::string& reason) const {
    throw WorldError(file_, line, reason);
  }
  [[noreturn]] void fail(const Field& f, const std::string& reason) const {
    fail(f.line, f.path + ": " + reason);
  }

  // The entries of a map, checked for unknown and repeated keys.
  class Map {
   public:
    Map(const Reader& r, const Field& f, std::initializer_list<const char*> allowed)
        : reader_(r), field_(f) {
      if (!f.node.IsMap()) {
        r.fail(f, "expected a map of keys, got " + describe(f.node));
      }
      std::map<std::string, int> seen;
      for (auto it = f.node.begin(); it != f.node.end(); ++it) {
        const int key_line = node_line(it->first);
        if (!it->first.IsScalar()) {
          r.fail(key_line, f.path + ": keys must be plain names");
        }
        const std::string key = it->first.Scalar();
        if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; }) ==
            allowed.end()) {
          std::string reason =
              "unknown key '" + key + "'" + (f.path.empty() ? "" : " in " + f.path);
          std::string best;
          std::size_t best_d = 3;
          for (const char* a : allowed) {
            const std::size_t d = edit_distance(key, a);
            if (d < best_d) {
              best_d = d;
              best = a;
            }
          }
          if (!best.empty()) {
            reason += " (did you mean '" + best + "'?)";
          } else {
            reason += " (allowed: " + join({allowed.begin(), allowed.end()}) + ")";
          }
          r.fail(key_line, reason);
        }
        if (const auto prev = seen.find(key); prev != seen.end()) {
          r.fail(key_line, f.path + ": key '" + key + "' given twice (first on line " +
                               std::to_string(prev->second) + ")");
        }
        seen.emplace(key, key_line);
        const int value_line = it->second.IsNull() ? key_line : node_line(it->second);
        entries_.emplace(key, Field{child(key), it->second, value_line ? value_line : key_line});
      }
    }

    std::optional<Field> get(const std::string& key) const {
      const auto it = entries_.find(key);
      if (it == entries_.end()) {
        return std::nullopt;
      }
      return it->second;
    }
    Field need(const std::string& key) const {
      auto f = get(key);
      if (!f) {
        reader_.fail(field_, "missing '" + key + "'");
      }
      return *f;
    }
    bool has(const std::string& key) const { return entries_.count(key) != 0; }
    const Field& field() const { return field_; }

   private:
    std::string child(const std::string& key) const {
      return field_.path.empty() ? key : field_.path + "." + key;
    }
    const Reader& reader_;
    Field field_;
    std::map<std::string, Field> entries_;
  };

  static std::string describe(const YAML::Node& n) {
    switch (n.Type()) {
      case YAML::NodeType::Null:
        return "nothing";
      case YAML::NodeType::Scalar:
        return "'" + n.Scalar() + "'";
      case YAML::NodeType::Sequence:
        return "a list";
      case YAML::NodeType::Map:
        return "a map";
      default:
        return "an undefined value";
    }
  }

  std::vector<Field> list(const Field& f) const {
    if (!f.node.IsSequence()) {
      fail(f, "expected a list, got " + describe(f.node));
    }
    std::vector<Field> out;
    std::size_t i = 0;
    for (const YAML::Node& n : f.node) {
      const int l = node_line(n);
      out.push_back({f.path + "[" + std::to_string(i++) + "]", n, l ? l : f.line});
    }
    return out;
  }

  double number(const Field& f) const {
    if (f.node.IsScalar()) {
      try {
        const double v = f.node.as<double>();
        if (std::isfinite(v)) {
          return v;
        }
      } catch (const YAML::BadConversion&) {
      }
    }
    fail(f, "expected a finite number, got " + describe(f.node));
  }

  // A length, size or radius: at least 1 mm.
  double positive(const Field& f) const {
    const double v = number(f);
    if (!(v >= kMinLength)) {
      fail(f, "must be a positive number of metres (at least 1 mm), got " + fmt(v));
    }
    return v;
  }

  long integer(const Field& f, long min, long max) const {
    if (f.node.IsScalar()) {
      try {
        const long v = f.node.as<long>();
        if (v >= min && v <= max) {
          return v;
        }
        fail(f, "must be an integer from " + std::to_string(min) + " to " + std::to_string(max) +
                    ", got " + std::to_string(v));
      } catch (const YAML::BadConversion&) {
      }
    }
    fail(f, "expected an integer, got " + describe(f.node));
  }

  std::string string(const Field& f) const {
    if (!f.node.IsScalar()) {
      fail(f, "expected a text, got " + describe(f.node));
    }
    return f.node.Scalar();
  }

  bool boolean(const Field& f) const {
    if (f.node.IsScalar()) {
      try {
        return f.node.as<bool>();
      } catch (const YAML::BadConversion&) {
      }
    }
    fail(f, "expected true or false, got " + describe(f.node));
  }

  std::vector<double> numbers(const Field& f, std::size_t n) const {
    if (!f.node.IsSequence() || f.node.size() != n) {
      fail(f, "expected a list of " + std::to_string(n) + " numbers, got " + describe(f.node) +
                  (f.node.IsSequence() ? " of " + std::to_string(f.node.size()) : ""));
    }
    std::vector<double> out;
    for (const Field& e : list(f)) {
      out.push_back(number(e));
    }
    return out;
  }

  Eigen::Vector2d point(const Field& f) const {
    const auto v = numbers(f, 2);
    return {v[0], v[1]};
  }

  Eigen::Vector3d vec3(const Field& f) const {
    const auto v = numbers(f, 3);
    return {v[0], v[1], v[2]};
  }

  cv::Vec3b color(const Field& f) const {
    if (!f.node.IsSequence() || f.node.size() != 3) {
      fail(f, "a colour is a list of 3 integers [r, g, b] from 0 to 255, got " + describe(f.node));
    }
    cv::Vec3b c;
    int k = 0;
    for (const Field& e : list(f)) {
      c[k++] = static_cast<std::uint8_t>(integer(e, 0, 255));
    }
    return c;
  }

 private:
  std::string file_;
};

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
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::ParserException& e) {
      r_.fail(e.mark.line >= 0 ? e.mark.line + 1 : 0, "YAML syntax error: " + e.msg);
    }
    if (root.IsNull()) {
      r_.fail(1, "empty world file (it starts with 'bcnav_world: 1')");
    }
    const Field top{"", root, node_line(root) ? node_line(root) : 1};
    if (!root.IsMap()) {
      r_.fail(top, "a world file is a map of keys, got " + Reader::describe(root));
    }
    check_version(top);

    const Reader::Map m(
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
      const Field f = m.need("role");
      const std::string role = r_.string(f);
      if (role != "train" && role != "test") {
        r_.fail(f, "role must be 'train' or 'test', got '" + role + "'");
      }
      w.test_world = role == "test";
    }
    if (auto f = m.get("ceiling_height")) {
      w.ceiling_height = r_.positive(*f);
    }
    w.robot_radius = kDefaultRobotRadius;
    if (auto f = m.get("robot_radius")) {
      w.robot_radius = r_.positive(*f);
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
  void check_version(const Field& top) {
    for (auto it = top.node.begin(); it != top.node.end(); ++it) {
      if (it->first.IsScalar() && it->first.Scalar() == "bcnav_world") {
        const int key_line = node_line(it->first);
        const Field f{"bcnav_world", it->second,
                      it->second.IsNull() ? key_line : node_line(it->second)};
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

  void read_textures(const Field& f, World& w) {
    if (!f.node.IsMap() || f.node.size() == 0) {
      r_.fail(
          f, "expected a map from texture names to texture specs, got " + Reader::describe(f.node));
    }
    for (auto it = f.node.begin(); it != f.node.end(); ++it) {
      const int key_line = node_line(it->first);
      if (!it->first.IsScalar() || it->first.Scalar().empty()) {
        r_.fail(key_line, "textures: a texture name must be a plain, non-empty name");
      }
      const std::string name = it->first.Scalar();
      if (const auto prev = texture_ids_.find(name); prev != texture_ids_.end()) {
        r_.fail(key_line, "textures: texture '" + name + "' defined twice (first on line " +
                              std::to_string(texture_lines_[prev->second]) + ")");
      }
      const int value_line = it->second.IsNull() ? key_line : node_line(it->second);
      const Field tf{"textures." + name, it->second, value_line ? value_line : key_line};
      const Reader::Map tm(r_, tf, {"kind", "colors", "tile", "seed", "file"});
      TextureSpec spec;
      spec.name = name;
      const Field kf = tm.need("kind");
      const std::string kind = r_.string(kf);
      if (!texture_kind_from_string(kind, spec.kind)) {
        std::vector<std::string> known;
        for (int k = 0; k <= static_cast<int>(TextureKind::kImage); ++k) {
          known.emplace_back(to_string(static_cast<TextureKind>(k)));
        }
        r_.fail(kf, "unknown texture kind '" + kind + "' (known: " + join(known) + ")");
      }
      if (auto cf = tm.get("colors")) {
        if (spec.kind == TextureKind::kImage) {
          r_.fail(*cf, "an image texture takes no colors");
        }
        for (const Field& e : r_.list(*cf)) {
          spec.colors.push_back(r_.color(e));
        }
      }
      if (auto sf = tm.get("tile")) {
        spec.tile_m = r_.positive(*sf);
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

  TextureId texture_ref(const Field& f) const {
    const std::string name = r_.string(f);
    const auto it = texture_ids_.find(name);
    if (it == texture_ids_.end()) {
      std::vector<std::string> defined;
      for (const auto& [n, id] : texture_ids_) {
        defined.push_back(n);
      }
      r_.fail(f, "undefined texture '" + name + "' (defined: " + join(defined) + ")");
    }
    return it->second;
  }

  double height(const Field& f, const World& w) const {
    const double h = r_.positive(f);
    if (h > w.ceiling_height + 1e-9) {
      r_.fail(f, "height " + fmt(h) + " m is above the ceiling (" + fmt(w.ceiling_height) + " m)");
    }
    return h;
  }

  void read_walls(const Field& f, World& w) {
    for (const Field& e : r_.list(f)) {
      const Reader::Map m(r_, e, {"from", "to", "polygon", "closed", "height", "texture"});
      const double h = m.has("height") ? height(m.need("height"), w) : w.ceiling_height;
      const TextureId tex = texture_ref(m.need("texture"));
      if (m.has("polygon")) {
        if (m.has("from") || m.has("to")) {
          r_.fail(e, "a wall is either 'from'/'to' or 'polygon', not both");
        }
        const bool closed = m.has("closed") ? r_.boolean(m.need("closed")) : true;
        const Field pf = m.need("polygon");
        const std::vector<Field> pts = r_.list(pf);
        const std::size_t need = closed ? 3 : 2;
        if (pts.size() < need) {
          r_.fail(pf, std::string(closed ? "a closed" : "an open") + " polygon needs at least " +
                          std::to_string(need) + " points, got " + std::to_string(pts.size()));
        }
        std::vector<Eigen::Vector2d> p;
        for (const Field& pt : pts) {
          p.push_back(r_.point(pt));
        }
        const std::size_t edges = closed ? p.size() : p.size() - 1;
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
        const Eigen::Vector2d a = r_.point(m.need("from"));
        const Eigen::Vector2d b = r_.point(m.need("to"));
        const double len = (b - a).norm();
        if (len < kMinLength) {
          r_.fail(e, "zero-length wall: 'from' and 'to' are " + fmt(len * 1000.0) +
                         " mm apart (at least 1 mm needed)");
        }
        w.walls.push_back({a, b, h, tex, SourceRef{e.line}});
      }
    }
  }

  void read_boxes(const Field& f, World& w) {
    for (const Field& e : r_.list(f)) {
      const Reader::Map m(r_, e, {"center", "size", "yaw_deg", "height", "texture"});
      Box b;
      b.center = r_.point(m.need("center"));
      const Field sf = m.need("size");
      const auto size = r_.numbers(sf, 2);
      if (!(size[0] >= kMinLength && size[1] >= kMinLength)) {
        r_.fail(sf, "box sizes must be positive (at least 1 mm), got [" + fmt(size[0]) + ", " +
                        fmt(size[1]) + "]");
      }
      b.size = {size[0], size[1]};
      if (auto yf = m.get("yaw_deg")) {
        b.yaw = r_.number(*yf) * kPi / 180.0;
      }
      b.height = height(m.need("height"), w);
      b.texture = texture_ref(m.need("texture"));
      b.source.line = e.line;
      w.boxes.push_back(b);
    }
  }

  void read_cylinders(const Field& f, World& w) {
    for (const Field& e : r_.list(f)) {
      const Reader::Map m(r_, e, {"center", "radius", "height", "texture"});
      Cylinder c;
      c.center = r_.point(m.need("center"));
      c.radius = r_.positive(m.need("radius"));
      c.height = height(m.need("height"), w);
      c.texture = texture_ref(m.need("texture"));
      c.source.line = e.line;
      w.cylinders.push_back(c);
    }
  }

  void read_lights(const Field& f, World& w) {
    const Reader::Map m(r_, f, {"ambient", "points"});
    if (auto af = m.get("ambient")) {
      w.lighting.ambient = r_.vec3(*af);
      if (w.lighting.ambient.minCoeff() < 0.0) {
        r_.fail(*af, "ambient light cannot be negative");
      }
    }
    if (auto pf = m.get("points")) {
      const std::vector<Field> pts = r_.list(*pf);
      if (pts.size() > kMaxLights) {
        r_.fail(*pf, "at most " + std::to_string(kMaxLights) + " point lights, got " +
                         std::to_string(pts.size()));
      }
      for (const Field& e : pts) {
        const Reader::Map lm(r_, e, {"position", "intensity", "color"});
        PointLight l;
        const Field posf = lm.need("position");
        l.position = r_.vec3(posf);
        if (!(l.position.z() > 0.0 && l.position.z() <= w.ceiling_height)) {
          r_.fail(posf, "a light must hang above the floor and not above the ceiling (z in (0, " +
                            fmt(w.ceiling_height) + "]), got z = " + fmt(l.position.z()));
        }
        if (auto inf = lm.get("intensity")) {
          l.intensity = r_.number(*inf);
          if (!(l.intensity > 0.0)) {
            r_.fail(*inf, "intensity must be positive, got " + fmt(l.intensity));
          }
        }
        if (auto cf = lm.get("color")) {
          l.color = r_.vec3(*cf);
          if (l.color.minCoeff() < 0.0) {
            r_.fail(*cf, "a light colour cannot be negative");
          }
        }
        w.lighting.lights.push_back(l);
      }
    }
  }

  void read_spawns(const Field& f, World& w) {
    const std::vector<Field> items = r_.list(f);
    if (items.empty()) {
      r_.fail(f, "no spawns: a world needs at least one spawn pose");
    }
    for (const Field& e : items) {
      const Reader::Map m(r_, e, {"x", "y", "yaw_deg"});
      Pose2 p;
      p.x = r_.number(m.need("x"));
      p.y = r_.number(m.need("y"));
      if (auto yf = m.get("yaw_deg")) {
        p.yaw = r_.number(*yf) * kPi / 180.0;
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
      const Field& f = spawn_fields_[i];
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

  Reader r_;
  std::string base_dir_;
  std::map<std::string, TextureId> texture_ids_;
  std::vector<int> texture_lines_;
  std::vector<Field> spawn_fields_;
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
                         "' (built-in worlds: " + join(builtin_world_names()) + ")");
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
