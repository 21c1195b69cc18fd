// The networks read a frame as its width x height x 3 bytes back to back, while the HAL and the
// wire (docs/topics.md) let a camera end each row with padding: step_bytes >= width x 3. The
// controller packs every frame the input monitor accepted, in place, before anything reads its
// pixels; this is the one place that closes the gap. A packed frame is left as it is.
// Allocation-free and noexcept: it runs on the control thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "hal/types.hpp"

namespace bcnav::fw::control {

// Moves each row up against the one before and sets step_bytes to width x 3. For the frames
// InputMonitor::check_image accepts (step_bytes >= width x 3, step_bytes x height within the
// buffer); a frame whose rows are shorter than its pixels is left untouched.
inline void pack_rows(hal::ImageData& frame) noexcept {
  const std::size_t row_bytes = std::size_t{frame.width} * 3;
  const std::size_t step = frame.step_bytes;
  if (step <= row_bytes) return;
  std::uint8_t* const pixels = frame.data.data();
  // Row y moves from y * step to y * row_bytes, never later: front to back, no row is
  // overwritten before it has moved (memmove: a row may overlap its own new place).
  for (std::size_t y = 1; y < frame.height; ++y) {
    std::memmove(pixels + y * row_bytes, pixels + y * step, row_bytes);
  }
  frame.step_bytes = static_cast<std::uint16_t>(row_bytes);
}

}  // namespace bcnav::fw::control
