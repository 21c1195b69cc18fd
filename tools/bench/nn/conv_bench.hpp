// Times the ConvNet (firmware_like/nn/convnet): float and int8 forward of one frame, the int8
// refresh, train_batch at each minibatch size B (one network per B, made before timing), and
// each layer's conv kernels alone, so the table can say which part of a training sample the
// kernels are.
#pragma once

#include <vector>

#include "tools/bench/nn/results.hpp"

namespace bcnav::tools::bench {

struct ConvBenchOptions {
  std::vector<int> batches{1, 8, 32};
  int warmup = 3;
  int reps = 30;
  bool int8_and_kernels = true;  // false: only the float forward and train_batch
};

// The built-in ConvNet, conv_arch(8).
ConvRun run_convnet(const ConvBenchOptions& options);

}  // namespace bcnav::tools::bench
