// Where a conv layer's per-channel requantization lives in the int8 arena: 5 int32 arrays
// (multiplier, left shift, right shift, mask, half) in the form the vector kernels read
// (int8_kernels.hpp's Requant). Written by the refresh, read by both forward paths. Internal to
// bcnav_nn_int8.
#pragma once

#include <cstdint>

#include "firmware_like/nn/int8/quantize.hpp"

namespace bcnav::fw::nn {

struct RqArrays {
  std::int32_t *mult, *lshift, *rshift, *mask, *half;

  // The arrays of a layer of c channels from p (5 * c int32).
  static RqArrays at(std::int32_t* p, int c) { return {p, p + c, p + 2 * c, p + 3 * c, p + 4 * c}; }
  void set(int i, QuantizedMultiplier m) const {
    mult[i] = m.multiplier;
    lshift[i] = m.shift > 0 ? m.shift : 0;
    rshift[i] = m.shift > 0 ? 0 : -m.shift;
    mask[i] = static_cast<std::int32_t>((std::int64_t(1) << rshift[i]) - 1);
    half[i] = mask[i] >> 1;
  }
  QuantizedMultiplier get(int i) const { return {mult[i], lshift[i] - rshift[i]}; }
};

}  // namespace bcnav::fw::nn
