// Recorded camera frames brought to the network's input size. The experiment records 256 x 256
// frames for the paper's network; the ConvNet takes 64 x 64. Area averaging (each output pixel
// the rounded mean of the block of input pixels it covers) is what a camera binning its sensor
// would give, and it is exact: a constant image stays the same constant.
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace bcnav::tools::train {

// An RGB8 image in memory: rows top to bottom, `step` bytes apart (step >= 3 * width).
struct Rgb8View {
  std::span<const std::uint8_t> bytes;
  int width = 0;
  int height = 0;
  int step = 0;
};

// Empty when `in` can be area-averaged to side x side (width and height are whole multiples
// of side, and the bytes hold every row), else why not, naming the sizes.
std::string check_area_resize(const Rgb8View& in, int side);

// Writes side x side x 3 packed bytes into out (out.size() must be side * side * 3). Each output
// pixel is the mean of its (width / side) x (height / side) block, rounded half up. Throws
// std::invalid_argument with check_area_resize's reason or on a wrong out size.
void area_resize(const Rgb8View& in, int side, std::span<std::uint8_t> out);

}  // namespace bcnav::tools::train
