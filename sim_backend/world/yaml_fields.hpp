// Strict reading of YAML fields (yaml-cpp), the machinery under the world loader: read this
// field, with this type, or fail naming the file, the line and the field.
//
// A field is a node with the path that names it in messages ("walls[2].height") and the line
// to report. The reader turns fields into numbers, integers in a range, texts, flags, lists,
// points, colours and maps whose keys are checked (an unknown key, with a suggestion, or a
// repeated one is refused). Every refusal is a WorldError (world_loader.hpp), "FILE:LINE:
// PATH: REASON". What a world file holds - its keys, their ranges, what refers to what - is
// world_loader.cpp's.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstddef>
#include <initializer_list>
#include <map>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace bcnav::sim {

// A value in the file: the node, a path naming it in messages ("walls[2].height"), and the
// line to report (the key's line when the value is empty).
struct YamlField {
  std::string path;
  YAML::Node node;
  int line = 0;
};

// The 1-based line of a node, 0 when it has none.
int yaml_line(const YAML::Node& n);

// The field `path` for the value of a map entry: on the value's line, or on the key's when the
// value is empty.
YamlField yaml_entry(std::string path, const YAML::Node& key, const YAML::Node& value);

// A node as messages show it: "nothing", "'the text'", "a list", "a map".
std::string describe_yaml(const YAML::Node& n);

// A number as refusals show it: up to 10 significant digits ("1000.5", "1e+20").
std::string format_number(double v);

// "a, b, c".
std::string comma_separated(const std::vector<std::string>& items);

class YamlReader {
 public:
  // `file` names the file in every error.
  explicit YamlReader(std::string file);

  // The document in `text`, as the field "" on its first line (line 1 if the root has none);
  // a syntax error fails on its line.
  YamlField document(const std::string& text) const;

  [[noreturn]] void fail(int line, const std::string& reason) const;
  // "PATH: REASON" on the field's line.
  [[noreturn]] void fail(const YamlField& f, const std::string& reason) const;

  // The entries of a map, checked for unknown and repeated keys.
  class Map {
   public:
    Map(const YamlReader& r, const YamlField& f, std::initializer_list<const char*> allowed);

    std::optional<YamlField> get(const std::string& key) const;
    YamlField need(const std::string& key) const;  // fails "missing 'KEY'" on the map
    bool has(const std::string& key) const { return entries_.count(key) != 0; }
    const YamlField& field() const { return field_; }

   private:
    std::string child(const std::string& key) const;

    const YamlReader& reader_;
    YamlField field_;
    std::map<std::string, YamlField> entries_;
  };

  std::vector<YamlField> list(const YamlField& f) const;  // its items, "PATH[i]"
  double number(const YamlField& f) const;                // finite
  long integer(const YamlField& f, long min, long max) const;
  std::string string(const YamlField& f) const;
  bool boolean(const YamlField& f) const;
  std::vector<double> numbers(const YamlField& f, std::size_t n) const;  // a list of n
  Eigen::Vector2d point(const YamlField& f) const;                       // [x, y]
  Eigen::Vector3d vec3(const YamlField& f) const;                        // [x, y, z]
  // The same, each number from min to max (inclusive), else "PATH: must be from MIN to MAX
  // UNIT, got V" on the number itself (a list's item: "PATH[i]"). `unit` is " m", " deg", "".
  double number(const YamlField& f, double min, double max, std::string_view unit) const;
  Eigen::Vector2d point(const YamlField& f, double min, double max, std::string_view unit) const;
  Eigen::Vector3d vec3(const YamlField& f, double min, double max, std::string_view unit) const;
  cv::Vec3b color(const YamlField& f) const;  // [r, g, b], integers from 0 to 255

 private:
  std::string file_;
};

}  // namespace bcnav::sim
