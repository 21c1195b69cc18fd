// Helpers shared by the world unit tests.
#pragma once

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace bcnav::sim::test {

// A small valid world; tests replace or insert lines to break it in one place.
inline const char* kTinyWorld =
    "bcnav_world: 1\n"                                                    // 1
    "name: tiny\n"                                                        // 2
    "role: train\n"                                                       // 3
    "textures:\n"                                                         // 4
    "  wall: {kind: solid, colors: [[200, 50, 50]]}\n"                    // 5
    "  ground: {kind: checkers, colors: [[0, 0, 0], [255, 255, 255]]}\n"  // 6
    "floor: ground\n"                                                     // 7
    "ceiling: wall\n"                                                     // 8
    "walls:\n"                                                            // 9
    "  - {polygon: [[0, 0], [4, 0], [4, 4], [0, 4]], texture: wall}\n"    // 10
    "spawns:\n"                                                           // 11
    "  - {x: 2, y: 2, yaw_deg: 90}\n";                                    // 12

inline std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

inline std::string join_lines(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

// `base` with line `n` (1-based) replaced by `text` (which may hold several lines).
inline std::string replace_line(const std::string& base, int n, const std::string& text) {
  auto lines = split_lines(base);
  lines.at(static_cast<std::size_t>(n - 1)) = text;
  return join_lines(lines);
}

// kTinyWorld with line `n` replaced by `text`.
inline std::string replace_line(int n, const std::string& text) {
  return replace_line(kTinyWorld, n, text);
}

// kTinyWorld with `text` inserted after line `n`, so that it becomes line n + 1.
inline std::string insert_after(int n, const std::string& text) {
  auto lines = split_lines(kTinyWorld);
  lines.insert(lines.begin() + n, text);
  return join_lines(lines);
}

// kTinyWorld without line `n`.
inline std::string remove_line(int n) {
  auto lines = split_lines(kTinyWorld);
  lines.erase(lines.begin() + (n - 1));
  return join_lines(lines);
}

// A fresh folder under the system's temporary folder, removed at the end of the scope.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("bcnav_world_test_" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::string write(const std::string& name, const std::string& text) const {
    const auto p = path_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }

 private:
  std::filesystem::path path_;
};

}  // namespace bcnav::sim::test
