// Strict YAML field reading: typed reads, checked maps, and errors naming file, line and field.
#include "sim_backend/world/yaml_fields.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string_view>
#include <utility>

#include "sim_backend/world/world_loader.hpp"

namespace bcnav::sim {

namespace {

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

}  // namespace

std::string format_number(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

int yaml_line(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

YamlField yaml_entry(std::string path, const YAML::Node& key, const YAML::Node& value) {
  const int key_line = yaml_line(key);
  const int value_line = value.IsNull() ? key_line : yaml_line(value);
  return {std::move(path), value, value_line ? value_line : key_line};
}

std::string describe_yaml(const YAML::Node& n) {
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

std::string comma_separated(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) {
    if (!out.empty()) {
      out += ", ";
    }
    out += s;
  }
  return out;
}

YamlReader::YamlReader(std::string file) : file_(std::move(file)) {}

YamlField YamlReader::document(const std::string& text) const {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    fail(e.mark.line >= 0 ? e.mark.line + 1 : 0, "YAML syntax error: " + e.msg);
  }
  const int line = yaml_line(root);
  return {"", root, line ? line : 1};
}

void YamlReader::fail(int line, const std::string& reason) const {
  throw WorldError(file_, line, reason);
}

void YamlReader::fail(const YamlField& f, const std::string& reason) const {
  fail(f.line, f.path + ": " + reason);
}

YamlReader::Map::Map(const YamlReader& r, const YamlField& f,
                     std::initializer_list<const char*> allowed)
    : reader_(r), field_(f) {
  if (!f.node.IsMap()) {
    r.fail(f, "expected a map of keys, got " + describe_yaml(f.node));
  }
  std::map<std::string, int> seen;
  for (auto it = f.node.begin(); it != f.node.end(); ++it) {
    const int key_line = yaml_line(it->first);
    if (!it->first.IsScalar()) {
      r.fail(key_line, f.path + ": keys must be plain names");
    }
    const std::string key = it->first.Scalar();
    if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; }) ==
        allowed.end()) {
      std::string reason = "unknown key '" + key + "'" + (f.path.empty() ? "" : " in " + f.path);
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
        reason += " (allowed: " + comma_separated({allowed.begin(), allowed.end()}) + ")";
      }
      r.fail(key_line, reason);
    }
    if (const auto prev = seen.find(key); prev != seen.end()) {
      r.fail(key_line, f.path + ": key '" + key + "' given twice (first on line " +
                           std::to_string(prev->second) + ")");
    }
    seen.emplace(key, key_line);
    entries_.emplace(key, yaml_entry(child(key), it->first, it->second));
  }
}

std::optional<YamlField> YamlReader::Map::get(const std::string& key) const {
  const auto it = entries_.find(key);
  if (it == entries_.end()) {
    return std::nullopt;
  }
  return it->second;
}

YamlField YamlReader::Map::need(const std::string& key) const {
  auto f = get(key);
  if (!f) {
    reader_.fail(field_, "missing '" + key + "'");
  }
  return *f;
}

std::string YamlReader::Map::child(const std::string& key) const {
  return field_.path.empty() ? key : field_.path + "." + key;
}

std::vector<YamlField> YamlReader::list(const YamlField& f) const {
  if (!f.node.IsSequence()) {
    fail(f, "expected a list, got " + describe_yaml(f.node));
  }
  std::vector<YamlField> out;
  std::size_t i = 0;
  for (const YAML::Node& n : f.node) {
    const int l = yaml_line(n);
    out.push_back({f.path + "[" + std::to_string(i++) + "]", n, l ? l : f.line});
  }
  return out;
}

double YamlReader::number(const YamlField& f) const {
  if (f.node.IsScalar()) {
    try {
      const double v = f.node.as<double>();
      if (std::isfinite(v)) {
        return v;
      }
    } catch (const YAML::BadConversion&) {
    }
  }
  fail(f, "expected a finite number, got " + describe_yaml(f.node));
}

long YamlReader::integer(const YamlField& f, long min, long max) const {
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
  fail(f, "expected an integer, got " + describe_yaml(f.node));
}

std::string YamlReader::string(const YamlField& f) const {
  if (!f.node.IsScalar()) {
    fail(f, "expected a text, got " + describe_yaml(f.node));
  }
  return f.node.Scalar();
}

bool YamlReader::boolean(const YamlField& f) const {
  if (f.node.IsScalar()) {
    try {
      return f.node.as<bool>();
    } catch (const YAML::BadConversion&) {
    }
  }
  fail(f, "expected true or false, got " + describe_yaml(f.node));
}

std::vector<double> YamlReader::numbers(const YamlField& f, std::size_t n) const {
  if (!f.node.IsSequence() || f.node.size() != n) {
    fail(f, "expected a list of " + std::to_string(n) + " numbers, got " + describe_yaml(f.node) +
                (f.node.IsSequence() ? " of " + std::to_string(f.node.size()) : ""));
  }
  std::vector<double> out;
  for (const YamlField& e : list(f)) {
    out.push_back(number(e));
  }
  return out;
}

Eigen::Vector2d YamlReader::point(const YamlField& f) const {
  const auto v = numbers(f, 2);
  return {v[0], v[1]};
}

Eigen::Vector3d YamlReader::vec3(const YamlField& f) const {
  const auto v = numbers(f, 3);
  return {v[0], v[1], v[2]};
}

double YamlReader::number(const YamlField& f, double min, double max, std::string_view unit) const {
  const double v = number(f);
  if (!(v >= min && v <= max)) {
    fail(f, "must be from " + format_number(min) + " to " + format_number(max) + std::string(unit) +
                ", got " + format_number(v));
  }
  return v;
}

Eigen::Vector2d YamlReader::point(const YamlField& f, double min, double max,
                                  std::string_view unit) const {
  (void)numbers(f, 2);  // the shape first: "a list of 2 numbers"
  const std::vector<YamlField> items = list(f);
  return {number(items[0], min, max, unit), number(items[1], min, max, unit)};
}

Eigen::Vector3d YamlReader::vec3(const YamlField& f, double min, double max,
                                 std::string_view unit) const {
  (void)numbers(f, 3);
  const std::vector<YamlField> items = list(f);
  return {number(items[0], min, max, unit), number(items[1], min, max, unit),
          number(items[2], min, max, unit)};
}

cv::Vec3b YamlReader::color(const YamlField& f) const {
  if (!f.node.IsSequence() || f.node.size() != 3) {
    fail(f,
         "a colour is a list of 3 integers [r, g, b] from 0 to 255, got " + describe_yaml(f.node));
  }
  cv::Vec3b c;
  int k = 0;
  for (const YamlField& e : list(f)) {
    c[k++] = static_cast<std::uint8_t>(integer(e, 0, 255));
  }
  return c;
}

}  // namespace bcnav::sim
