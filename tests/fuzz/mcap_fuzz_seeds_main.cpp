// Writes the MCAP fuzz seeds into a directory: the seed corpus of mcap_reader_libfuzzer.
//   mcap_fuzz_seeds DIR
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>

#include "tests/fuzz/mcap_fuzz_seeds.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: mcap_fuzz_seeds DIR\n");
    return 2;
  }
  try {
    const std::filesystem::path dir = argv[1];
    std::filesystem::create_directories(dir);
    for (const auto& [name, bytes] : bcnav::mcap::fuzz::seeds(dir.string())) {
      std::ofstream f(dir / name, std::ios::binary | std::ios::trunc);
      f.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
      if (!f) {
        std::fprintf(stderr, "mcap_fuzz_seeds: cannot write %s\n", (dir / name).c_str());
        return 1;
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mcap_fuzz_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
