// Loading and validating world files (format: docs/world-format.md).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "sim_backend/world/world.hpp"

namespace bcnav::sim {

// A world file that cannot be used. what() reads "FILE:LINE: REASON"; line is 0 when the
// problem is not tied to a line (an unreadable file), and what() then reads "FILE: REASON".
class WorldError : public std::runtime_error {
 public:
  WorldError(std::string file, int line, std::string reason);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  int line_;
  std::string reason_;
};

// The newest world format version this build reads.
inline constexpr int kWorldFormatVersion = 1;

// Loads a world file. Relative texture image paths resolve against the file's folder.
World load_world_file(const std::string& path);

// Loads a world from YAML text; `file_for_errors` names it in errors and `base_dir` resolves
// relative image paths.
World load_world_string(const std::string& yaml, const std::string& file_for_errors,
                        const std::string& base_dir);

// `name_or_path`: a built-in world name (a file NAME.yaml in the worlds folder) or a path.
World load_world(const std::string& name_or_path);

// The folder of the built-in worlds: $BCNAV_WORLDS_DIR if set, else the source tree's.
std::string worlds_dir();
std::vector<std::string> builtin_world_names();  // sorted
inline constexpr const char* kDefaultWorld = "train_open_square";

}  // namespace bcnav::sim
