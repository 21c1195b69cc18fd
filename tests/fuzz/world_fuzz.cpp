// libFuzzer entry point for worlds: any bytes are loaded as a world file; a world that loads
// is sensed by the laser and the camera (world_sense.hpp). The loader may refuse the text with
// a WorldError naming the file and a line; anything else - a crash, a sanitizer report (UBSan
// also catches a NaN or an out-of-range float turned into a pixel), another exception, a
// sensor output that is not finite - is a bug.
//
// Built with clang into world_libfuzzer (tests/fuzz/CMakeLists.txt), with the sources of the
// loader, the outline and the sensors compiled in.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "sim_backend/world/world_loader.hpp"
#include "tests/fuzz/world_sense.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace bcnav;
  const std::string text(reinterpret_cast<const char*>(data), size);
  sim::World world;
  try {
    // Relative image paths resolve against a folder that does not exist.
    world = sim::load_world_string(text, "fuzz.yaml", "/nonexistent/bcnav-world-fuzz");
  } catch (const sim::WorldError& e) {
    if (e.file() != "fuzz.yaml" || e.line() < 0 || e.reason().empty()) {
      std::fprintf(stderr, "a WorldError without file, line or reason: %s\n", e.what());
      std::abort();
    }
    return 0;
  }
  const std::string why = test::sense_world(world);
  if (!why.empty()) {
    std::fprintf(stderr, "loaded world fails the sensors: %s\n", why.c_str());
    std::abort();
  }
  return 0;
}
