// Shared by the peer programs (bcnav-bench-peer-opencv, bcnav-bench-peer-torch,
// bcnav-bench-peer-torch-conv): the paper network's shapes, timing, command-line arguments,
// and the line protocol bcnav-bench nn reads from them.
//
// A peer prints, besides free text, lines of the form
//   bcnav-peer <key> <value...>
// e.g. "bcnav-peer forward_ms 12.3 11.9 13.0" (median min max over the repetitions) or
// "bcnav-peer blas /usr/lib/x86_64-linux-gnu/openblas-pthread/libblas.so.3".
//
// Nothing here includes OpenCV or torch: each peer program adds its own framework.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "tools/bench/nn/timing.hpp"

namespace bcnav::tools::bench::peer {

// The paper's network (nn/arch.hpp paper_arch(d)): 256x256x3 input, conv3x3 valid 32 + ReLU +
// maxpool 2x2, conv3x3 valid 32 + ReLU + maxpool 2x2, flatten, dense 128 + ReLU, dense d,
// sigmoid. Batch 1.
struct Shape {
  int in_h = 256, in_w = 256, in_c = 3, conv1 = 32, conv2 = 32, dense = 128, out = 8;
  int p2_h() const { return ((in_h - 2) / 2 - 2) / 2; }
  int p2_w() const { return ((in_w - 2) / 2 - 2) / 2; }
  int flat() const { return p2_h() * p2_w() * conv2; }
};

using bench::Stats;
using bench::stats_of;

using bench::time_ms;

inline void emit(const char* key, const Stats& s) {
  std::printf("bcnav-peer %s %.6f %.6f %.6f\n", key, s.median, s.min, s.max);
  std::fflush(stdout);
}
inline void emit(const char* key, const std::string& value) {
  std::printf("bcnav-peer %s %s\n", key, value.c_str());
  std::fflush(stdout);
}

// The first mapped file of this process whose path contains `needle` (from /proc/self/maps),
// or "-" - to report which BLAS and which malloc a run really used.
inline std::string mapped_library(const std::string& needle) {
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line)) {
    const auto slash = line.find('/');
    if (slash == std::string::npos) continue;
    const std::string path = line.substr(slash);
    const auto base = path.rfind('/');
    if (path.find(needle, base) != std::string::npos) return path;
  }
  return "-";
}

// "--name N" from the command line, or `fallback`.
inline int arg_int(int argc, char** argv, const std::string& name, int fallback) {
  for (int i = 1; i + 1 < argc; ++i)
    if (argv[i] == name) return std::atoi(argv[i + 1]);
  return fallback;
}

// "--name a,b,c" from the command line as integers, or `fallback`.
inline std::vector<int> arg_ints(int argc, char** argv, const std::string& name,
                                 std::vector<int> fallback) {
  for (int i = 1; i + 1 < argc; ++i) {
    if (argv[i] != name) continue;
    std::vector<int> v;
    const std::string s = argv[i + 1];
    std::size_t at = 0;
    while (at < s.size()) {
      const std::size_t comma = std::min(s.find(',', at), s.size());
      if (comma > at) v.push_back(std::atoi(s.substr(at, comma - at).c_str()));
      at = comma + 1;
    }
    return v;
  }
  return fallback;
}

inline void emit_environment() {
  emit("blas", mapped_library("libblas.so"));
  emit("openblas", mapped_library("libopenblas"));
  const std::string je = mapped_library("jemalloc");
  emit("malloc", je == "-" ? std::string("glibc") : je);
  const char* pre = std::getenv("LD_PRELOAD");
  emit("ld_preload", pre && *pre ? pre : "-");
}

}  // namespace bcnav::tools::bench::peer
