// The one definition of a prediction's error against the laser's labels, used for the loss of
// every frame, of every training sample and of the untrained reference: the mean of the squared
// differences, summed in double. Allocation-free; empty spans give 0.
#pragma once

#include <algorithm>
#include <cstddef>
#include <span>

namespace bcnav::fw::control {

inline double mean_squared_error(std::span<const float> predicted, std::span<const float> target) {
  const std::size_t n = std::min(predicted.size(), target.size());
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double e = static_cast<double>(predicted[i]) - target[i];
    s += e * e;
  }
  return n == 0 ? 0.0 : s / static_cast<double>(n);
}

}  // namespace bcnav::fw::control
