// Area averaging of RGB8 frames to the network input (frame_resize.hpp).
#include "tools/train/frame_resize.hpp"

#include <stdexcept>

namespace bcnav::tools::train {

std::string check_area_resize(const Rgb8View& in, int side) {
  const std::string size = std::to_string(in.width) + "x" + std::to_string(in.height);
  if (side < 1) return "the network input size must be at least 1 pixel";
  if (in.width < 1 || in.height < 1) return "the frame is " + size + ": empty";
  if (in.step < 3 * in.width) {
    return "the frame is " + size + " RGB8 but its rows are " + std::to_string(in.step) +
           " bytes apart (at least " + std::to_string(3 * in.width) + " needed)";
  }
  const auto needed = static_cast<std::size_t>(in.step) * static_cast<std::size_t>(in.height - 1) +
                      static_cast<std::size_t>(3 * in.width);
  if (in.bytes.size() < needed) {
    return "the frame is " + size + " but holds only " + std::to_string(in.bytes.size()) +
           " bytes (" + std::to_string(needed) + " needed)";
  }
  if (in.width < side || in.height < side || in.width % side != 0 || in.height % side != 0) {
    return "a " + size + " frame cannot be area-averaged to the network's " + std::to_string(side) +
           "x" + std::to_string(side) + " input (width and height must be whole multiples of it)";
  }
  return {};
}

void area_resize(const Rgb8View& in, int side, std::span<std::uint8_t> out) {
  if (const std::string why = check_area_resize(in, side); !why.empty()) {
    throw std::invalid_argument("area_resize: " + why);
  }
  const std::size_t s = static_cast<std::size_t>(side);
  if (out.size() != s * s * 3) {
    throw std::invalid_argument("area_resize: the output holds " + std::to_string(out.size()) +
                                " bytes, " + std::to_string(s * s * 3) + " needed");
  }
  const int fx = in.width / side, fy = in.height / side;
  const std::uint32_t n = static_cast<std::uint32_t>(fx) * static_cast<std::uint32_t>(fy);
  for (int oy = 0; oy < side; ++oy) {
    for (int ox = 0; ox < side; ++ox) {
      std::uint32_t sum[3] = {0, 0, 0};
      for (int y = oy * fy; y < (oy + 1) * fy; ++y) {
        const std::uint8_t* row =
            in.bytes.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(in.step);
        for (int x = ox * fx; x < (ox + 1) * fx; ++x) {
          for (int c = 0; c < 3; ++c) sum[c] += row[3 * x + c];
        }
      }
      std::uint8_t* px = out.data() + (static_cast<std::size_t>(oy) * s + ox) * 3;
      for (int c = 0; c < 3; ++c) px[c] = static_cast<std::uint8_t>((sum[c] + n / 2) / n);
    }
  }
}

}  // namespace bcnav::tools::train
