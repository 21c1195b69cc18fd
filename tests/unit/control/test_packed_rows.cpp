// pack_rows (control/packed_rows.hpp): a frame with padded rows becomes the same pixels packed
// back to back, as the networks read them; a packed frame is left as it is.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <memory>

#include "firmware_like/control/packed_rows.hpp"

namespace bcnav::fw::control {
namespace {

std::uint8_t pixel(int x, int y, int c) {
  return static_cast<std::uint8_t>((x * 7 + y * 13 + c * 61) % 251);
}

// A w x h RGB8 frame whose rows are `step` bytes apart; the padding holds 0xEE.
std::unique_ptr<hal::ImageData> frame(int w, int h, int step) {
  auto f = std::make_unique<hal::ImageData>();
  f->width = static_cast<std::uint16_t>(w);
  f->height = static_cast<std::uint16_t>(h);
  f->step_bytes = static_cast<std::uint16_t>(step);
  f->encoding = hal::PixelEncoding::kRgb8;
  f->data.fill(0xEE);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < 3; ++c) {
        f->data[static_cast<std::size_t>(y * step + x * 3 + c)] = pixel(x, y, c);
      }
    }
  }
  return f;
}

void expect_packed(const hal::ImageData& f, int w, int h) {
  EXPECT_EQ(f.step_bytes, w * 3);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < 3; ++c) {
        ASSERT_EQ(f.data[static_cast<std::size_t>((y * w + x) * 3 + c)], pixel(x, y, c))
            << "x " << x << " y " << y << " c " << c;
      }
    }
  }
}

TEST(PackRows, PaddedRowsComeOutPacked) {
  for (const int pad : {1, 2, 16, 384}) {
    SCOPED_TRACE(pad);
    auto f = frame(64, 48, 64 * 3 + pad);
    pack_rows(*f);
    expect_packed(*f, 64, 48);
  }
}

TEST(PackRows, APaddedFrameThatFillsTheBufferComesOutPacked) {
  // 128 x 128 at 1536 bytes a row: step x height is exactly hal::kMaxImageBytes.
  static_assert(1536 * 128 == hal::kMaxImageBytes);
  auto f = frame(128, 128, 1536);
  pack_rows(*f);
  expect_packed(*f, 128, 128);
}

TEST(PackRows, APackedFrameIsLeftAsItIs) {
  auto f = frame(32, 32, 96);
  const auto before = std::make_unique<hal::ImageData>(*f);
  pack_rows(*f);
  EXPECT_EQ(f->step_bytes, 96);
  EXPECT_EQ(f->data, before->data);
}

TEST(PackRows, RowsShorterThanThePixelsAreLeftAlone) {
  // Not a frame the input monitor accepts; pack_rows must not make it worse.
  auto f = frame(32, 8, 96);
  f->step_bytes = 40;
  const auto before = std::make_unique<hal::ImageData>(*f);
  pack_rows(*f);
  EXPECT_EQ(f->step_bytes, 40);
  EXPECT_EQ(f->data, before->data);
}

}  // namespace
}  // namespace bcnav::fw::control
