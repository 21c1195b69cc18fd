// Times our network (bcnav_nn): float forward, int8 forward, one training step and the int8
// refresh of one configuration at one thread count.
#pragma once

#include <string>

#include "tools/bench/nn/results.hpp"

namespace bcnav::tools::bench {

// config: "paper" | "authors" | "small" (all with d = 8 outputs).
NetRun run_network(const std::string& config, int threads, int warmup, int reps);

// Known configuration names, in the order "all" runs them.
inline constexpr const char* kConfigs[] = {"paper", "authors", "small"};

}  // namespace bcnav::tools::bench
