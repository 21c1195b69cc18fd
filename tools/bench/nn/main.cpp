// bcnav-bench: benchmark programs of bcnav. Subcommand `nn`: the CNN (firmware_like/nn) -
// float forward, int8 forward, one training step and the int8 refresh of paper_arch(8),
// authors_arch(8) (and small_arch(8)) at 1 and 2 threads, and the ConvNet (conv_arch(8):
// forward, int8 forward, train_batch at several minibatch sizes), against the machine's
// measured peak and memory bandwidth, and (built with -DBCNAV_PEERS=ON) against the same
// networks in OpenCV dnn and libtorch. A benchmark, not a test: it prints figures and never fails
// on speed. docs/benchmarks.md explains every figure.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <sstream>
#include <string>
#include <vector>

#include "firmware_like/nn/cpu_features.hpp"
#include "tools/bench/nn/conv_bench.hpp"
#include "tools/bench/nn/conv_report.hpp"
#include "tools/bench/nn/machine.hpp"
#include "tools/bench/nn/nn_bench.hpp"
#include "tools/bench/nn/peers.hpp"
#include "tools/bench/nn/report.hpp"

namespace {

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

std::vector<int> int_list(const std::string& s) {
  std::vector<int> out;
  for (const auto& t : split_list(s)) out.push_back(std::stoi(t));
  return out;
}

// "" when every item of a comma list is an integer in [lo, hi], else what is wrong.
std::string check_int_list(const std::string& s, int lo, int hi, const char* what) {
  if (split_list(s).empty()) return std::string(what) + ": empty list";
  for (const auto& t : split_list(s)) {
    try {
      std::size_t used = 0;
      const int v = std::stoi(t, &used);
      if (used != t.size()) return std::string(what) + ": not a number: " + t;
      if (v < lo || v > hi)
        return std::string(what) + " must be " + std::to_string(lo) + " to " + std::to_string(hi) +
               ", not " + t;
    } catch (...) {
      return std::string(what) + ": not a number: " + t;
    }
  }
  return std::string();
}

constexpr const char* kConvConfig = "conv";  // the ConvNet, conv_arch(8)

struct NnOptions {
  std::string config = "paper,authors,conv";
  std::string threads = "1,2";
  int reps = 30;
  int warmup = 3;
  std::string isa;  // empty = best
  std::string json;
  std::string peers = "on";  // on | off | only
  int peer_reps = 10;
  std::string torch_variants = "all";
  std::string batches = "1,8,32";
  std::string conv_torch_variants = "torch-refblas,torch-openblas-glibc-nommap";
  bool quick_machine = false;
};

int run_nn(const NnOptions& o) {
  using namespace bcnav::tools::bench;
  // Cap the network's ISA before any network (or NetworkOptions) exists.
  if (!o.isa.empty()) setenv("BCNAV_NN_ISA", o.isa.c_str(), 1);

  BenchResults r;
  r.isa_requested =
      o.isa.empty() ? (std::getenv("BCNAV_NN_ISA") ? std::getenv("BCNAV_NN_ISA") : "best") : o.isa;
  r.reps = o.reps;
  r.warmup = o.warmup;
  r.peers_built = peers_built();

  std::vector<std::string> configs;
  bool conv = false;
  for (const auto& c : split_list(o.config)) {
    if (c == "all") {
      for (const char* k : kConfigs) configs.emplace_back(k);
      conv = true;
    } else if (c == kConvConfig) {
      conv = true;
    } else {
      configs.push_back(c);
    }
  }
  const std::vector<int> threads = int_list(o.threads);
  const std::vector<int> batches = int_list(o.batches);

  std::fprintf(stderr, "bcnav-bench nn: measuring the machine ...\n");
  r.machine = measure_machine(o.quick_machine || o.reps <= 1);
  print_machine(stdout, r.machine);
  std::fprintf(stdout, "network ISA: %s (requested %s)\n",
               bcnav::fw::nn::isa_name(bcnav::fw::nn::best_isa()), r.isa_requested.c_str());
  std::fflush(stdout);

  if (o.peers != "only") {
    for (const auto& c : configs) {
      for (int t : threads) {
        std::fprintf(stderr, "bcnav-bench nn: %s, %d thread(s) ...\n", c.c_str(), t);
        try {
          r.runs.push_back(run_network(c, t, o.warmup, o.reps));
        } catch (const std::exception& e) {
          std::fprintf(stderr, "bcnav-bench nn: %s at %d threads failed: %s\n", c.c_str(), t,
                       e.what());
        }
      }
    }
    if (!r.runs.empty()) print_runs(stdout, r);
    std::fflush(stdout);
    if (conv) {
      // The ConvNet is single-threaded: one run, whatever --threads says.
      std::fprintf(stderr, "bcnav-bench nn: conv ...\n");
      ConvBenchOptions co;
      co.batches = batches;
      co.warmup = o.warmup;
      co.reps = o.reps;
      try {
        r.conv_runs.push_back(run_convnet(co));
      } catch (const std::exception& e) {
        std::fprintf(stderr, "bcnav-bench nn: conv failed: %s\n", e.what());
      }
      print_conv_runs(stdout, r);
      std::fflush(stdout);
    }
  }

  if (o.peers != "off" && r.peers_built && !configs.empty()) {
    PeerOptions po;
    po.reps = o.peer_reps;
    po.warmup = o.warmup < 2 ? o.warmup : 2;
    po.torch_variants = o.torch_variants;
    r.peers = run_peers(po);
  }
  if (o.peers != "off" && !configs.empty()) print_peers(stdout, r);
  if (o.peers != "off" && r.peers_built && conv) {
    ConvPeerOptions cp;
    cp.reps = o.peer_reps;
    cp.warmup = o.warmup < 2 ? o.warmup : 2;
    cp.batches = batches;
    cp.threads = threads;
    cp.torch_variants = o.conv_torch_variants;
    ConvBenchOptions adjacent;  // ours again, with the peer's repetitions
    adjacent.batches = batches;
    adjacent.warmup = cp.warmup;
    adjacent.reps = cp.reps;
    adjacent.int8_and_kernels = false;
    cp.before_each = [&](PeerRun& p) {
      std::fprintf(stderr, "bcnav-bench nn: conv (next to the peer) ...\n");
      const ConvRun ours = run_convnet(adjacent);
      p.ours_forward = ours.forward;
      p.ours_train = ours.train;
    };
    r.conv_peers = run_conv_peers(cp);
    print_conv_peers(stdout, r);
  }

  if (!o.json.empty()) {
    if (write_json(o.json, r)) {
      std::fprintf(stderr, "bcnav-bench nn: wrote %s\n", o.json.c_str());
    } else {
      std::fprintf(stderr, "bcnav-bench nn: could not write %s\n", o.json.c_str());
      return 1;
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bcnav benchmarks (docs/benchmarks.md)", "bcnav-bench"};
  app.require_subcommand(1);
  NnOptions o;
  auto* nn = app.add_subcommand(
      "nn", "the CNN and the ConvNet: forward, int8 forward, training, int8 refresh; peers");
  nn->add_option("--config", o.config, "paper|authors|small|conv|all, or a comma list")
      ->capture_default_str()
      ->check([](const std::string& s) -> std::string {
        for (const auto& c : split_list(s))
          if (c != "paper" && c != "authors" && c != "small" && c != kConvConfig && c != "all")
            return "unknown config " + c;
        return std::string();
      });
  nn->add_option("--threads", o.threads, "thread counts, comma list (NetworkOptions::threads)")
      ->capture_default_str()
      ->check([](const std::string& s) { return check_int_list(s, 1, 64, "threads"); });
  nn->add_option("--batches", o.batches, "conv: minibatch sizes B of train_batch, comma list")
      ->capture_default_str()
      ->check([](const std::string& s) { return check_int_list(s, 1, 256, "batch"); });
  nn->add_option("--reps", o.reps, "timed repetitions per operation (the median is reported)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  nn->add_option("--warmup", o.warmup, "untimed calls before the timed ones")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  nn->add_option("--isa", o.isa, "cap the network's ISA (sets BCNAV_NN_ISA): portable|avx2|avx512")
      ->check(CLI::IsMember({"portable", "avx2", "avx512"}));
  nn->add_option("--json", o.json, "also write all figures to this JSON file");
  nn->add_option("--peers", o.peers, "on|off|only: run the peers (if built with BCNAV_PEERS)")
      ->capture_default_str()
      ->check(CLI::IsMember({"on", "off", "only"}));
  nn->add_option("--peer-reps", o.peer_reps, "timed repetitions per peer operation")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  std::string variants_help = "libtorch variants: all, or a comma list of";
  for (const auto& v : bcnav::tools::bench::torch_variants()) variants_help += " " + v.name;
  nn->add_option("--torch-variants", o.torch_variants, variants_help)->capture_default_str();
  nn->add_option("--conv-torch-variants", o.conv_torch_variants,
                 "the libtorch variants of the conv peer (same names), comma list or all")
      ->capture_default_str();
  nn->add_flag("--quick-machine", o.quick_machine, "shorter peak/bandwidth measurement");
  CLI11_PARSE(app, argc, argv);
  if (nn->parsed()) return run_nn(o);
  return 0;
}
