// Area averaging of recorded frames to the network's input size: exact on constant images,
// the rounded block mean otherwise, and a clear refusal for sizes that do not divide.
#include <gtest/gtest.h>

#include <numeric>
#include <vector>

#include "tools/train/frame_resize.hpp"

namespace bcnav::tools::train {
namespace {

TEST(FrameResize, ConstantImageStaysExactlyConstant) {
  // 256 x 256 with 8 padding bytes per row, as a frame with a wider step would have.
  const int w = 256, h = 256, step = 3 * w + 8;
  std::vector<std::uint8_t> in(static_cast<std::size_t>(step) * h, 0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      in[static_cast<std::size_t>(y * step + 3 * x)] = 201;
      in[static_cast<std::size_t>(y * step + 3 * x + 1)] = 7;
      in[static_cast<std::size_t>(y * step + 3 * x + 2)] = 255;
    }
  }
  std::vector<std::uint8_t> out(64 * 64 * 3, 1);
  area_resize({in, w, h, step}, 64, out);
  for (std::size_t i = 0; i < out.size(); i += 3) {
    ASSERT_EQ(out[i], 201) << i;
    ASSERT_EQ(out[i + 1], 7) << i;
    ASSERT_EQ(out[i + 2], 255) << i;
  }
}

TEST(FrameResize, EachOutputPixelIsItsBlockMeanRoundedHalfUp) {
  // 4 x 4 -> 2 x 2, each 2 x 2 block with its own values.
  std::vector<std::uint8_t> in(4 * 4 * 3, 0);
  auto px = [&](int x, int y, int c) -> std::uint8_t& {
    return in[static_cast<std::size_t>((y * 4 + x) * 3 + c)];
  };
  // Top-left block, red: 0, 1, 2, 3 -> 6 / 4 = 1.5 -> 2. Green: 10, 10, 10, 11 -> 10.25 -> 10.
  px(0, 0, 0) = 0;
  px(1, 0, 0) = 1;
  px(0, 1, 0) = 2;
  px(1, 1, 0) = 3;
  px(0, 0, 1) = 10;
  px(1, 0, 1) = 10;
  px(0, 1, 1) = 10;
  px(1, 1, 1) = 11;
  // Bottom-right block, blue: 255 x 3 and 0 -> 191.25 -> 191.
  px(2, 2, 2) = 255;
  px(3, 2, 2) = 255;
  px(2, 3, 2) = 255;
  std::vector<std::uint8_t> out(2 * 2 * 3);
  area_resize({in, 4, 4, 12}, 2, out);
  EXPECT_EQ(out[0], 2);
  EXPECT_EQ(out[1], 10);
  EXPECT_EQ(out[2], 0);
  EXPECT_EQ(out[(1 * 2 + 1) * 3 + 2], 191);
  EXPECT_EQ(out[(0 * 2 + 1) * 3 + 0], 0);
}

TEST(FrameResize, SameSizeIsACopy) {
  std::vector<std::uint8_t> in(16 * 16 * 3);
  std::iota(in.begin(), in.end(), std::uint8_t{0});
  std::vector<std::uint8_t> out(in.size());
  area_resize({in, 16, 16, 48}, 16, out);
  EXPECT_EQ(out, in);
}

TEST(FrameResize, RefusesSizesThatDoNotDivideAndSaysWhy) {
  std::vector<std::uint8_t> in(100 * 100 * 3);
  const std::string why = check_area_resize({in, 100, 100, 300}, 64);
  EXPECT_NE(why.find("100x100"), std::string::npos) << why;
  EXPECT_NE(why.find("64x64"), std::string::npos) << why;
  std::vector<std::uint8_t> out(64 * 64 * 3);
  EXPECT_THROW(area_resize({in, 100, 100, 300}, 64, out), std::invalid_argument);
  // Smaller than the input: no upsampling.
  EXPECT_FALSE(check_area_resize({in, 32, 32, 96}, 64).empty());
  // Rows that do not fit the bytes.
  EXPECT_NE(check_area_resize({std::span(in).first(1000), 64, 64, 192}, 64).find("bytes"),
            std::string::npos);
  EXPECT_TRUE(check_area_resize({in, 64, 64, 192}, 64).empty());
}

}  // namespace
}  // namespace bcnav::tools::train
