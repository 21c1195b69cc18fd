// What the bcnav-train tests record: constant camera images and laser ranges that change from
// tick to tick (the labels come from them). The recordings themselves are written with
// tests/support/synthetic_run.hpp's McapRun, as the analysis and report tests write theirs.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

namespace bcnav::tools::train::test {

// A constant image of side x side pixels.
inline std::vector<std::uint8_t> constant_image(int side, std::uint8_t r, std::uint8_t g,
                                                std::uint8_t b) {
  std::vector<std::uint8_t> img(static_cast<std::size_t>(side) * side * 3);
  for (std::size_t i = 0; i < img.size(); i += 3) {
    img[i] = r;
    img[i + 1] = g;
    img[i + 2] = b;
  }
  return img;
}

// The ranges of tick k of the test runs: 24 rays that change from tick to tick, the one ahead
// sweeping between 0.5 and 4.5 m.
inline std::vector<float> sweeping_ranges(int k) {
  std::vector<float> r(24);
  for (int i = 0; i < 24; ++i) {
    r[static_cast<std::size_t>(i)] = static_cast<float>(2.5 + 2.0 * std::sin(0.37 * k + 0.9 * i));
  }
  return r;
}

}  // namespace bcnav::tools::train::test
