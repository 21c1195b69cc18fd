#include "tools/bench/nn/conv_bench.hpp"

#include <cstdint>
#include <memory>
#include <random>
#include <span>
#include <stdexcept>
#include <string>

#include "firmware_like/nn/convnet/conv_kernels.hpp"
#include "firmware_like/nn/convnet/convnet.hpp"
#include "tools/bench/nn/timing.hpp"

namespace bcnav::tools::bench {
namespace {

namespace nn = fw::nn;

std::vector<float> random_floats(std::size_t n, std::mt19937& rng) {
  std::uniform_real_distribution<float> d(-1.0f, 1.0f);
  std::vector<float> v(n);
  for (auto& x : v) x = d(rng);
  return v;
}

// The options every timed network gets: the defaults the controller uses (AdamW, MSE, no
// averaging), a weight decay so the decoupled decay is part of the update (the libtorch peer
// gets the same one), and the batch.
nn::ConvNetOptions options_for(int batch) {
  nn::ConvNetOptions o;
  o.seed = 7;
  o.isa = nn::best_isa();  // capped by BCNAV_NN_ISA (set from --isa before this)
  o.batch = batch;
  o.optimizer.kind = nn::OptimizerKind::kAdamW;
  o.optimizer.weight_decay = 0.01f;
  return o;
}

// Each layer's three kernels, one sample, on random data (the weight gradient accumulates into
// a buffer that is never read: the kernel's cost does not depend on its values).
std::vector<ConvKernelTiming> time_kernels(const nn::ConvNetArch& a, const nn::ConvKernels& k,
                                           int warmup, int reps) {
  std::vector<ConvKernelTiming> out;
  std::mt19937 rng(99);
  for (int l = 0; l < a.layers; ++l) {
    const int in_hw = l == 0 ? a.in : a.map(l - 1);
    const nn::ConvS2Geom g{in_hw, in_hw, a.in_c(l), a.channels[l]};
    const auto in = random_floats(std::size_t(in_hw) * in_hw * g.in_c, rng);
    const auto w = random_floats(9 * std::size_t(g.in_c) * g.out_c, rng);
    const auto d_out = random_floats(std::size_t(g.out_h()) * g.out_w() * g.out_c, rng);
    std::vector<float> w_t(w.size()), z(d_out.size()), d_in(in.size()), dw(w.size());
    nn::transpose_weights(g, w.data(), w_t.data());
    ConvKernelTiming t;
    t.layer = l;
    t.in_hw = in_hw;
    t.in_c = g.in_c;
    t.out_c = g.out_c;
    t.macs = double(g.out_h()) * g.out_w() * g.out_c * 9 * g.in_c;
    t.forward = timed(warmup, reps, [&] { k.forward(g, in.data(), w.data(), z.data()); });
    if (l > 0) {
      t.backward_data =
          timed(warmup, reps, [&] { k.backward_data(g, d_out.data(), w_t.data(), d_in.data()); });
    }
    t.backward_weights =
        timed(warmup, reps, [&] { k.backward_weights(g, in.data(), d_out.data(), dw.data()); });
    out.push_back(t);
  }
  return out;
}

}  // namespace

ConvRun run_convnet(const ConvBenchOptions& o) {
  const nn::ConvNetArch a = nn::conv_arch(8);
  ConvRun r;
  r.arch = nn::describe(a);
  r.work = ConvWorkModel::of(a);
  r.parameters = nn::ConvNetLayout::of(a).values;

  std::mt19937 rng(12345);
  int widest = 1;
  for (int b : o.batches) widest = std::max(widest, b);
  std::vector<std::uint8_t> rgb(a.input_size() * std::size_t(widest));
  for (auto& v : rgb) v = static_cast<std::uint8_t>(rng() & 0xff);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<float> target(std::size_t(a.out) * widest);
  for (auto& v : target) v = unit(rng);
  std::vector<float> out(static_cast<std::size_t>(a.out));
  const auto frame = std::span<const std::uint8_t>(rgb).first(a.input_size());

  {
    auto net = std::make_unique<nn::ConvNet>(a, options_for(1));
    r.isa = nn::isa_name(net->isa());
    r.kernels = nn::conv_kernels_for(net->isa()).name;
    // The float forward passes also record the int8 activation ranges the refresh needs.
    r.forward = timed(o.warmup, o.reps, [&] { net->forward(frame, out); });
    if (o.int8_and_kernels) {
      net->refresh_int8();
      r.forward_int8 = timed(o.warmup, o.reps, [&] { net->forward_int8(frame, out); });
      r.refresh_int8 = timed(o.warmup, o.reps, [&] { net->refresh_int8(); });
    }
  }
  for (int b : o.batches) {
    auto net = std::make_unique<nn::ConvNet>(a, options_for(b));
    const auto images = std::span<const std::uint8_t>(rgb).first(a.input_size() * b);
    const auto targets = std::span<const float>(target).first(std::size_t(a.out) * b);
    BatchTiming t;
    t.batch = b;
    t.update = timed(o.warmup, o.reps, [&] { (void)net->train_batch(images, targets, b); });
    r.train.push_back(t);
  }
  if (o.int8_and_kernels) {
    r.layers =
        time_kernels(a, nn::conv_kernels_for(nn::supported_isa(nn::best_isa())), o.warmup, o.reps);
  }
  return r;
}

}  // namespace bcnav::tools::bench
