// What bcnav-bench nn measured: the machine, our network per configuration and thread count,
// the ConvNet, and the peers. Filled by nn_bench.cpp, conv_bench.cpp and peers.cpp, printed by
// report.cpp and conv_report.cpp.
#pragma once

#include <string>
#include <vector>

#include "tools/bench/nn/conv_work_model.hpp"
#include "tools/bench/nn/machine.hpp"
#include "tools/bench/nn/work_model.hpp"

namespace bcnav::tools::bench {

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

// One minibatch size's training time: `update` is one call (one optimizer step over `batch`
// samples); per sample = update / batch.
struct BatchTiming {
  int batch = 1;
  Timing update;
  double per_sample_ms() const { return update.measured ? update.median_ms / batch : 0; }
};

// One conv kernel call (one sample) of one ConvNet layer, timed alone on random data.
struct ConvKernelTiming {
  int layer = 0;  // 0-based
  int in_hw = 0, in_c = 0, out_c = 0;
  double macs = 0;  // of one call (forward, backward_data and backward_weights are equal)
  Timing forward, backward_data, backward_weights;  // backward_data not run for layer 0
};

struct ConvRun {
  std::string arch;     // "conv(64px, 32-32-64-64-128, head 64, out 8)"
  std::string isa;      // ConvNet::isa()
  std::string kernels;  // the conv kernels that ISA picks (conv_kernels_for): "avx2", ...
  int threads = 1;
  ConvWorkModel work;
  std::size_t parameters = 0;
  Timing forward, forward_int8, refresh_int8;
  std::vector<BatchTiming> train;  // train_batch at each B of --batches
  std::vector<ConvKernelTiming> layers;
};

struct PeerRun {
  std::string name;         // "opencv", "torch-refblas", ...
  std::string description;  // how it was run
  std::string command;      // the exact command line (environment included)
  bool ok = false;
  std::string error;
  std::string framework, blas, malloc, ld_preload;
  Timing forward, train_step;
  // The ConvNet peer only: its thread count and train_batch at each B; and ours (1 thread),
  // timed again just before this peer ran, so that each ratio compares times taken close
  // together on a machine whose load drifts.
  int threads = 1;
  std::vector<BatchTiming> train_batches;
  Timing ours_forward;
  std::vector<BatchTiming> ours_train;
};

struct BenchResults {
  MachineInfo machine;
  std::string isa_requested;  // --isa, or "best"
  int reps = 0, warmup = 0;
  std::vector<NetRun> runs;
  bool peers_built = false;
  std::vector<PeerRun> peers;
  std::vector<ConvRun> conv_runs;
  std::vector<PeerRun> conv_peers;
};

}  // namespace bcnav::tools::bench
