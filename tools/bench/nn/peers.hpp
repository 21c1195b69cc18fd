// The peers of bcnav-bench nn: the same network (paper_arch(8), batch 1, one thread) in OpenCV
// dnn and libtorch, and the ConvNet (conv_arch(8), minibatches, 1 and 2 threads) in libtorch. Each
// peer is its own program (bcnav-bench-peer-opencv, bcnav-bench-peer-torch, built only with
// -DBCNAV_PEERS=ON) run as a child process, so this program links neither framework and every
// libtorch run can get its own BLAS and malloc (LD_LIBRARY_PATH, LD_PRELOAD, MALLOC_CONF; see
// docs/benchmarks.md).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "tools/bench/nn/results.hpp"

namespace bcnav::tools::bench {

struct PeerOptions {
  int warmup = 2;
  int reps = 10;
  bool opencv = true;
  // Which libtorch variants to run: "all" or a comma list of names (see peer_variants()).
  std::string torch_variants = "all";
};

// True when this binary was built with BCNAV_PEERS=ON.
bool peers_built();

// Names and descriptions of the libtorch variants, in run order.
struct TorchVariant {
  std::string name, description;
};
std::vector<TorchVariant> torch_variants();

std::vector<PeerRun> run_peers(const PeerOptions& options);

struct ConvPeerOptions {
  int warmup = 2;
  int reps = 10;
  std::vector<int> batches{1, 8, 32};
  std::vector<int> threads{1, 2};
  // Which libtorch variants (torch_variants() names), comma list or "all".
  std::string torch_variants = "torch-refblas,torch-openblas-glibc-nommap";
  // Called just before each peer runs (to time ours next to it: PeerRun::ours_*), if set.
  std::function<void(PeerRun&)> before_each;
};

// bcnav-bench-peer-torch-conv once per variant and thread count, on conv_arch(8)'s shape.
std::vector<PeerRun> run_conv_peers(const ConvPeerOptions& options);

}  // namespace bcnav::tools::bench
