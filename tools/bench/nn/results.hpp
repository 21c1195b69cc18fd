// What bcnav-bench nn measured: the machine, our network per configuration and thread count,
// and the peers. Filled by nn_bench.cpp and peers.cpp, printed by report.cpp.
#pragma once

#include <string>
#include <vector>

#include "machine.hpp"
#include "work_model.hpp"

namespace bcnav::bench {

struct Timing {
  bool measured = false;
  double median_ms = 0, min_ms = 0, max_ms = 0;
  int reps = 0;
};

struct NetRun {
  std::string config;  // "paper", "authors", "small"
  std::string arch;    // "paper_arch(8)"
  std::string shape;   // human-readable layers
  std::string isa;     // the ISA the network really uses (Network::isa())
  int threads = 1;
  WorkModel work;
  std::size_t parameters = 0;
  Timing forward, forward_int8, train_step, refresh_int8;
};

struct PeerRun {
  std::string name;         // "opencv", "torch-refblas", ...
  std::string description;  // how it was run
  std::string command;      // the exact command line (environment included)
  bool ok = false;
  std::string error;
  std::string framework, blas, malloc, ld_preload;
  Timing forward, train_step;
};

struct BenchResults {
  MachineInfo machine;
  std::string isa_requested;  // --isa, or "best"
  int reps = 0, warmup = 0;
  std::vector<NetRun> runs;
  bool peers_built = false;
  std::vector<PeerRun> peers;
};

}  // namespace bcnav::bench
