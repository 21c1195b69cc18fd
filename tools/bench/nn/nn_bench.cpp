#include "tools/bench/nn/nn_bench.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

#include "firmware_like/nn/network.hpp"
#include "tools/bench/nn/timing.hpp"

namespace bcnav::tools::bench {
namespace {

namespace nn = fw::nn;

std::string shape_of(const nn::Arch& a) {
  std::string s = std::to_string(a.in_h) + "x" + std::to_string(a.in_w) + "x" +
                  std::to_string(a.in_c) + " > conv3x3 " + std::to_string(a.conv1) +
                  " relu pool > conv3x3 " + std::to_string(a.conv2) + " relu pool > dense " +
                  std::to_string(a.dense) + (a.dense_relu ? " relu" : " linear");
  if (a.dropout > 0) s += " dropout " + std::to_string(a.dropout).substr(0, 4);
  return s + " > dense " + std::to_string(a.out) + " sigmoid";
}

template <nn::Arch A>
NetRun run_arch(const char* config, const char* arch_name, int threads, int warmup, int reps) {
  NetRun r;
  r.config = config;
  r.arch = arch_name;
  r.shape = shape_of(A);
  r.threads = threads;
  r.work = WorkModel::of(A);
  r.parameters = nn::parameter_count(A);

  nn::NetworkOptions options;
  options.threads = threads;
  options.isa = nn::best_isa();  // capped by BCNAV_NN_ISA (set from --isa before this)
  options.seed = 7;
  auto net = std::make_unique<nn::Network<A>>(options);
  r.isa = nn::isa_name(net->isa());

  std::mt19937 rng(12345);
  std::vector<std::uint8_t> rgb(A.input_size());
  for (auto& v : rgb) v = static_cast<std::uint8_t>(rng() & 0xff);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<float> target(static_cast<std::size_t>(A.out));
  for (auto& v : target) v = unit(rng);
  std::vector<float> out(static_cast<std::size_t>(A.out));

  // The float forward passes also calibrate the int8 activation ranges, so the refresh and the
  // int8 forward after them work on a calibrated copy.
  r.forward = timed(warmup, reps, [&] { net->forward(rgb, out); });
  net->refresh_int8();
  r.forward_int8 = timed(warmup, reps, [&] { net->forward_int8(rgb, out); });
  r.train_step = timed(warmup, reps, [&] { (void)net->train_step(rgb, target); });
  // After a training step, as in the learner: the refresh reuses the per-row abs-max of dense1
  // that the fused update computed, so it is one streaming pass over the float weights.
  r.refresh_int8 = timed(warmup, reps, [&] { net->refresh_int8(); });
  return r;
}

}  // namespace

NetRun run_network(const std::string& config, int threads, int warmup, int reps) {
  if (config == "paper")
    return run_arch<nn::paper_arch(8)>("paper", "paper_arch(8)", threads, warmup, reps);
  if (config == "authors")
    return run_arch<nn::authors_arch(8)>("authors", "authors_arch(8)", threads, warmup, reps);
  if (config == "small")
    return run_arch<nn::small_arch(8)>("small", "small_arch(8)", threads, warmup, reps);
  throw std::invalid_argument("unknown configuration: " + config);
}

}  // namespace bcnav::tools::bench
