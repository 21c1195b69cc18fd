// Mutation fuzzing of the world loader: every built-in world file, damaged in thousands of
// seeded ways, must load or be refused with a WorldError that names the file and a line
// inside it; every damaged world that still loads must then survive the sensors - laser scans
// from a few poses with finite ranges within the laser's limits, and small camera frames
// (world_sense.hpp). Any other exception, a crash or a hang is a failure. Deterministic for a
// seed, so a failure reproduces; BCNAV_FUZZ_ITERATIONS runs it longer.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "sim_backend/world/world_loader.hpp"
#include "tests/fuzz/world_sense.hpp"

namespace bcnav::sim {
namespace {

int iterations() {
  const char* env = std::getenv("BCNAV_FUZZ_ITERATIONS");
  return env != nullptr ? std::max(1, std::atoi(env)) : 100;
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Small, structure-aware damage: YAML punctuation, numbers, whole lines.
std::string mutate(const std::string& text, std::mt19937& rng) {
  std::string s = text;
  auto pick = [&](std::size_t n) {
    return static_cast<std::size_t>(rng() % std::max<std::size_t>(n, 1));
  };
  static const std::vector<std::string> tokens = {"{",
                                                  "}",
                                                  "[",
                                                  "]",
                                                  ":",
                                                  ",",
                                                  "-",
                                                  "\n",
                                                  " ",
                                                  "#",
                                                  "'",
                                                  "\"",
                                                  "&a",
                                                  "*a",
                                                  "!!str",
                                                  "0",
                                                  "-1",
                                                  "1e308",
                                                  "1e20",
                                                  "-1000",
                                                  "1000",
                                                  "0.001",
                                                  "1e-9",
                                                  "nan",
                                                  ".inf",
                                                  "-.inf",
                                                  "0.0",
                                                  "99",
                                                  "null",
                                                  "~",
                                                  "yes",
                                                  "\t",
                                                  "kind: image",
                                                  "file: missing.png",
                                                  "texture: nope",
                                                  "height: 0",
                                                  "radius: -1"};
  const int edits = 1 + static_cast<int>(rng() % 4);
  for (int e = 0; e < edits && !s.empty(); ++e) {
    switch (rng() % 7) {
      case 0:
        s[pick(s.size())] = static_cast<char>(rng() % 128);
        break;  // flip a byte
      case 1:
        s.erase(pick(s.size()), 1 + pick(8));
        break;  // delete
      case 2:
        s.insert(pick(s.size()), tokens[pick(tokens.size())]);
        break;   // insert token
      case 3: {  // duplicate a line
        const std::size_t a = s.rfind('\n', pick(s.size()));
        const std::size_t start = a == std::string::npos ? 0 : a + 1;
        const std::size_t end = s.find('\n', start);
        if (end != std::string::npos) s.insert(start, s.substr(start, end - start + 1));
        break;
      }
      case 4: {  // drop a line
        const std::size_t a = s.rfind('\n', pick(s.size()));
        const std::size_t start = a == std::string::npos ? 0 : a + 1;
        const std::size_t end = s.find('\n', start);
        s.erase(start, end == std::string::npos ? std::string::npos : end - start + 1);
        break;
      }
      case 5: {  // change a number
        const std::size_t p = s.find_first_of("0123456789", pick(s.size()));
        if (p != std::string::npos) s[p] = static_cast<char>('0' + rng() % 10);
        break;
      }
      default:
        s.resize(pick(s.size()));
        break;  // truncate
    }
  }
  return s;
}

TEST(WorldLoaderFuzz, DamagedWorldFilesLoadOrFailWithFileAndLine) {
  const int n = iterations();
  int refused = 0;
  int loaded = 0;
  for (const std::string& name : builtin_world_names()) {
    const std::string path = worlds_dir() + "/" + name + ".yaml";
    const std::string original = read(path);
    ASSERT_FALSE(original.empty()) << path;
    const int lines = static_cast<int>(std::count(original.begin(), original.end(), '\n')) + 64;
    std::mt19937 rng(static_cast<std::uint32_t>(std::hash<std::string>{}(name)&0xffffffffu));
    for (int i = 0; i < n; ++i) {
      const std::string damaged = mutate(original, rng);
      try {
        const World w = load_world_string(damaged, name + ".fuzz.yaml", worlds_dir());
        EXPECT_FALSE(w.spawns.empty()) << name << " iteration " << i;
        EXPECT_EQ(test::sense_world(w), "") << name << " iteration " << i << "\n--- input ---\n"
                                            << damaged;
        ++loaded;
      } catch (const WorldError& e) {
        ++refused;
        EXPECT_EQ(e.file(), name + ".fuzz.yaml");
        EXPECT_GE(e.line(), 0);
        EXPECT_LE(e.line(), lines) << e.what();
        EXPECT_FALSE(e.reason().empty()) << name << " iteration " << i;
      } catch (const std::exception& e) {
        ADD_FAILURE() << name << " iteration " << i << ": not a WorldError: " << e.what()
                      << "\n--- input ---\n"
                      << damaged;
      }
    }
  }
  // The mutations must mostly break things, or this fuzzes nothing.
  EXPECT_GT(refused, loaded / 4);
  std::printf("world loader fuzz: %d refused, %d still valid\n", refused, loaded);
}

}  // namespace
}  // namespace bcnav::sim
