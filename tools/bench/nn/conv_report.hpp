// Printing the ConvNet's part of bcnav-bench nn: our runs (forward, int8, train_batch per B,
// the conv kernels alone), the libtorch peer with its per-sample ratios against ours from the
// same run, and their JSON.
#pragma once

#include <cstdio>

#include "tools/bench/nn/results.hpp"

namespace bcnav::tools::bench {

void print_conv_runs(std::FILE* out, const BenchResults& r);
void print_conv_peers(std::FILE* out, const BenchResults& r);
// The "conv_runs" and "conv_peers" members (each followed by a comma but the last), for
// write_json.
void json_conv(std::FILE* f, const BenchResults& r);

}  // namespace bcnav::tools::bench
