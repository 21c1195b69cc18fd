// bcnav-bench: benchmark programs of bcnav. Subcommand `nn`: the CNN (firmware_like/nn) -
// float forward, int8 forward, one training step and the int8 refresh of paper_arch(8),
// authors_arch(8) (and small_arch(8)) at 1 and 2 threads, against the machine's measured peak
// and memory bandwidth, and (built with -DBCNAV_PEERS=ON) against the same network in OpenCV dnn
// and libtorch. A benchmark, not a test: it prints figures and never fails on speed.
// docs/benchmarks.md explains every figure.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <sstream>
#include <string>
#include <vector>

#include "machine.hpp"
#include "nn/cpu_features.hpp"
#include "nn_bench.hpp"
#include "peers.hpp"
#include "report.hpp"

namespace {

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

struct NnOptions {
  std::string config = "paper,authors";
  std::string threads = "1,2";
  int reps = 30;
  int warmup = 3;
  std::string isa;  // empty = best
  std::string json;
  std::string peers = "on";  // on | off | only
  int peer_reps = 10;
  std::string torch_variants = "all";
  bool quick_machine = false;
};

int run_nn(const NnOptions& o) {
  using namespace bcnav::bench;
  // Cap the network's ISA before any network (or NetworkOptions) exists.
  if (!o.isa.empty()) setenv("BCNAV_NN_ISA", o.isa.c_str(), 1);

  BenchResults r;
  r.isa_requested =
      o.isa.empty() ? (std::getenv("BCNAV_NN_ISA") ? std::getenv("BCNAV_NN_ISA") : "best") : o.isa;
  r.reps = o.reps;
  r.warmup = o.warmup;
  r.peers_built = peers_built();

  std::vector<std::string> configs;
  for (const auto& c : split_list(o.config)) {
    if (c == "all") {
      for (const char* k : kConfigs) configs.emplace_back(k);
    } else {
      configs.push_back(c);
    }
  }
  std::vector<int> threads;
  for (const auto& t : split_list(o.threads)) threads.push_back(std::stoi(t));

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
    print_runs(stdout, r);
    std::fflush(stdout);
  }

  if (o.peers != "off" && r.peers_built) {
    PeerOptions po;
    po.reps = o.peer_reps;
    po.warmup = o.warmup < 2 ? o.warmup : 2;
    po.torch_variants = o.torch_variants;
    r.peers = run_peers(po);
  }
  if (o.peers != "off") print_peers(stdout, r);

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
      "nn", "the CNN: forward, int8 forward, training step, int8 refresh; peers");
  nn->add_option("--config", o.config, "paper|authors|small|all, or a comma list")
      ->capture_default_str()
      ->check([](const std::string& s) -> std::string {
        for (const auto& c : split_list(s))
          if (c != "paper" && c != "authors" && c != "small" && c != "all")
            return "unknown config " + c;
        return std::string();
      });
  nn->add_option("--threads", o.threads, "thread counts, comma list (NetworkOptions::threads)")
      ->capture_default_str()
      ->check([](const std::string& s) -> std::string {
        for (const auto& t : split_list(s)) {
          try {
            if (std::stoi(t) < 1) return "threads must be >= 1";
          } catch (...) {
            return "not a number: " + t;
          }
        }
        return std::string();
      });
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
  for (const auto& v : bcnav::bench::torch_variants()) variants_help += " " + v.name;
  nn->add_option("--torch-variants", o.torch_variants, variants_help)->capture_default_str();
  nn->add_flag("--quick-machine", o.quick_machine, "shorter peak/bandwidth measurement");
  CLI11_PARSE(app, argc, argv);
  if (nn->parsed()) return run_nn(o);
  return 0;
}
