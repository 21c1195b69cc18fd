// bcnav-bench-peer-torch-conv: the ConvNet (firmware_like/nn/convnet, conv_arch) in libtorch
// (Debian libtorch-dev 1.13, CPU): the same layers - per conv layer Conv2d 3x3 stride 2
// padding 1 without bias, BatchNorm2d, ReLU; Flatten; Linear + ReLU (the head); Linear;
// Sigmoid - trained with MSE and AdamW (weight decay on the conv and dense weights only, as
// ours). Times the forward of one frame (eval mode: running statistics, NoGradGuard) and one
// training update per minibatch size B (train mode: zero_grad, forward, mse_loss, backward,
// AdamW step, loss.item()). Built only with -DBCNAV_PEERS=ON; bcnav-bench nn runs it as a
// child process per BLAS/malloc variant and thread count and passes the shape, so both sides
// time the same network.
//
//   bcnav-bench-peer-torch-conv [--in 64] [--channels 32,32,64,64,128] [--head 64] [--out 8]
//       [--batches 1,8,32] [--threads 1] [--reps N] [--warmup N]
#include <torch/torch.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "tools/bench/nn/peer_common.hpp"

int main(int argc, char** argv) {
  namespace pr = bcnav::tools::bench::peer;
  const int reps = pr::arg_int(argc, argv, "--reps", 20);
  const int warmup = pr::arg_int(argc, argv, "--warmup", 3);
  const int in = pr::arg_int(argc, argv, "--in", 64);
  const std::vector<int> channels = pr::arg_ints(argc, argv, "--channels", {32, 32, 64, 64, 128});
  const int head = pr::arg_int(argc, argv, "--head", 64);
  const int out = pr::arg_int(argc, argv, "--out", 8);
  const std::vector<int> batches = pr::arg_ints(argc, argv, "--batches", {1, 8, 32});
  const int threads = pr::arg_int(argc, argv, "--threads", 1);
  const float lr = 1e-3f, weight_decay = 0.01f;  // as conv_bench.cpp gives ours
  if (channels.empty() || head < 1 || out < 1 || in < 8 || threads < 1) {
    std::fprintf(stderr, "peer-torch-conv: bad shape arguments\n");
    return 2;
  }

  at::set_num_threads(threads);
  at::set_num_interop_threads(1);
  torch::manual_seed(1);
  torch::nn::Sequential net;
  int c_in = 3, map = in;
  for (const int c : channels) {
    net->push_back(
        torch::nn::Conv2d(torch::nn::Conv2dOptions(c_in, c, 3).stride(2).padding(1).bias(false)));
    net->push_back(torch::nn::BatchNorm2d(torch::nn::BatchNorm2dOptions(c).momentum(0.1)));
    net->push_back(torch::nn::ReLU());
    c_in = c;
    map = (map + 1) / 2;
  }
  const int flat = map * map * c_in;
  net->push_back(torch::nn::Flatten());
  net->push_back(torch::nn::Linear(flat, head));
  net->push_back(torch::nn::ReLU());
  net->push_back(torch::nn::Linear(head, out));
  net->push_back(torch::nn::Sigmoid());

  std::vector<torch::Tensor> decay, no_decay;
  for (const auto& p : net->parameters()) (p.dim() > 1 ? decay : no_decay).push_back(p);
  std::vector<torch::optim::OptimizerParamGroup> groups;
  groups.emplace_back(decay, std::make_unique<torch::optim::AdamWOptions>(
                                 torch::optim::AdamWOptions(lr).weight_decay(weight_decay)));
  groups.emplace_back(no_decay, std::make_unique<torch::optim::AdamWOptions>(
                                    torch::optim::AdamWOptions(lr).weight_decay(0.0)));
  torch::optim::AdamW opt(groups, torch::optim::AdamWOptions(lr));

  const torch::Tensor frame = torch::rand({1, 3, in, in});  // NCHW floats in [0,1)
  torch::Tensor y;
  net->eval();
  auto forward = [&] {
    torch::NoGradGuard no_grad;
    y = net->forward(frame);
  };
  forward();
  if (y.numel() != out) {
    std::fprintf(stderr, "peer-torch-conv: output has %lld values, expected %d\n",
                 static_cast<long long>(y.numel()), out);
    return 1;
  }
  pr::emit("framework", std::string("libtorch ") + TORCH_VERSION);
  pr::emit("threads", std::to_string(at::get_num_threads()));
  pr::emit("forward_ms", pr::time_ms(warmup, reps, forward));

  net->train();
  float loss_value = 0;
  for (const int b : batches) {
    const torch::Tensor x = torch::rand({b, 3, in, in});
    const torch::Tensor target = torch::rand({b, out});
    auto train_batch = [&] {
      opt.zero_grad();
      torch::Tensor loss = torch::mse_loss(net->forward(x), target);
      loss.backward();
      opt.step();
      loss_value = loss.item<float>();
    };
    pr::emit(("train_ms_b" + std::to_string(b)).c_str(), pr::time_ms(warmup, reps, train_batch));
  }
  pr::emit("loss", std::to_string(loss_value));
  pr::emit_environment();
  return 0;
}
