// bcnav-bench-peer-torch: the paper's network in libtorch (Debian libtorch-dev 1.13, CPU, one
// thread); times the forward pass (NoGradGuard) and one training step (zero_grad, forward, MSE
// loss, backward, SGD lr 0.001 momentum 0.9 Nesterov). Built only with -DBCNAV_PEERS=ON;
// bcnav-bench nn runs it as a child process, once per BLAS/malloc variant
// (docs/benchmarks.md): which BLAS and malloc were really loaded is reported from
// /proc/self/maps.
//
//   bcnav-bench-peer-torch [--reps N] [--warmup N] [--train-reps N] [--out D]
#include <torch/torch.h>

#include <cstdio>
#include <string>

#include "tools/bench/nn/peer_common.hpp"

int main(int argc, char** argv) {
  namespace pr = bcnav::tools::bench::peer;
  const int reps = pr::arg_int(argc, argv, "--reps", 20);
  const int warmup = pr::arg_int(argc, argv, "--warmup", 3);
  const int train_reps = pr::arg_int(argc, argv, "--train-reps", reps);
  pr::Shape s;
  s.out = pr::arg_int(argc, argv, "--out", 8);

  at::set_num_threads(1);
  at::set_num_interop_threads(1);
  torch::manual_seed(1);
  torch::nn::Sequential net(
      torch::nn::Conv2d(torch::nn::Conv2dOptions(s.in_c, s.conv1, 3)),  // valid, stride 1
      torch::nn::ReLU(), torch::nn::MaxPool2d(torch::nn::MaxPool2dOptions(2)),
      torch::nn::Conv2d(torch::nn::Conv2dOptions(s.conv1, s.conv2, 3)), torch::nn::ReLU(),
      torch::nn::MaxPool2d(torch::nn::MaxPool2dOptions(2)),  // floor: 125 -> 62
      torch::nn::Flatten(), torch::nn::Linear(s.flat(), s.dense), torch::nn::ReLU(),
      torch::nn::Linear(s.dense, s.out), torch::nn::Sigmoid());
  torch::optim::SGD opt(net->parameters(),
                        torch::optim::SGDOptions(0.001).momentum(0.9).nesterov(true));

  const torch::Tensor x = torch::rand({1, s.in_c, s.in_h, s.in_w});  // NCHW floats in [0,1)
  const torch::Tensor target = torch::rand({1, s.out});
  torch::Tensor y;
  auto forward = [&] {
    torch::NoGradGuard no_grad;
    y = net->forward(x);
  };
  float loss_value = 0;
  auto train_step = [&] {
    opt.zero_grad();
    torch::Tensor loss = torch::mse_loss(net->forward(x), target);
    loss.backward();
    opt.step();
    loss_value = loss.item<float>();
  };
  forward();
  if (y.numel() != s.out) {
    std::fprintf(stderr, "peer-torch: output has %lld values, expected %d\n",
                 static_cast<long long>(y.numel()), s.out);
    return 1;
  }
  pr::emit("framework", std::string("libtorch ") + TORCH_VERSION);
  pr::emit("threads", std::to_string(at::get_num_threads()));
  pr::emit("forward_ms", pr::time_ms(warmup, reps, forward));
  pr::emit("train_ms", pr::time_ms(warmup, train_reps, train_step));
  pr::emit("loss", std::to_string(loss_value));
  pr::emit_environment();
  return 0;
}
