// How much work each measured operation does, computed from the Arch's shapes, so a time can be
// turned into GFLOP/s and compared with the machine's peak and memory bandwidth.
//
// Multiply-accumulates (1 MAC = 2 FLOP), per layer, of one forward pass:
//   conv1   c1_h*c1_w*conv1 * 9*in_c        conv2   c2_h*c2_w*conv2 * 9*conv1
//   dense1  flat*dense                      dense2  dense*out
// (= Arch::forward_macs(); bias adds, ReLU, pooling and the sigmoid are not counted).
//
// One training step (Network::train_step) = forward + backward + update. The backward pass
// computes, for every layer, the weight gradient (as many MACs as its forward) and, for every
// layer but conv1, the input gradient (again as many MACs as its forward; conv1's input is the
// image, whose gradient nobody needs). So
//   train MACs = forward + (conv1 + conv2 + dense1 + dense2) + (conv2 + dense1 + dense2)
//              = 3 * forward - conv1.
// The Nesterov update (a few FLOP per parameter, memory-bound) is not counted as FLOP; it is in
// the memory floor below. int8 forward counts the same MACs as integer operations (GOP/s).
//
// Memory floor: dense1's weight matrix (flat*dense values, 63 MB for paper_arch) does not fit in
// any cache, so each operation must stream it at least once from memory:
//   forward float   4 bytes/weight (read W)
//   forward int8    1 byte/weight  (read the int8 W)
//   train step      20 bytes/weight: forward reads W (4); backward+update reads W and its
//                   momentum and writes both (16) - writes counted at the read bandwidth, so
//                   this is an optimistic floor
//   refresh_int8    5 bytes/weight (read float W, write int8 W)
// floor time = bytes / measured read bandwidth (of the thread count used).
#pragma once

#include <cstddef>

#include "firmware_like/nn/arch.hpp"

namespace bcnav::tools::bench {

struct WorkModel {
  double conv1_macs = 0, conv2_macs = 0, dense1_macs = 0, dense2_macs = 0;
  double forward_macs = 0, train_macs = 0;
  double dense1_weights = 0;

  double forward_flop() const { return 2 * forward_macs; }
  double train_flop() const { return 2 * train_macs; }
  double forward_float_bytes() const { return 4 * dense1_weights; }
  double forward_int8_bytes() const { return 1 * dense1_weights; }
  double train_bytes() const { return 20 * dense1_weights; }
  double refresh_bytes() const { return 5 * dense1_weights; }

  static constexpr WorkModel of(const fw::nn::Arch& a) {
    WorkModel w;
    w.conv1_macs = double(a.c1_h()) * a.c1_w() * a.conv1 * 9 * a.in_c;
    w.conv2_macs = double(a.c2_h()) * a.c2_w() * a.conv2 * 9 * a.conv1;
    w.dense1_macs = double(a.flat()) * a.dense;
    w.dense2_macs = double(a.dense) * a.out;
    w.forward_macs = w.conv1_macs + w.conv2_macs + w.dense1_macs + w.dense2_macs;
    w.train_macs = 3 * w.forward_macs - w.conv1_macs;
    w.dense1_weights = double(a.flat()) * a.dense;
    return w;
  }
};

static_assert(WorkModel::of(fw::nn::paper_arch(8)).forward_macs ==
              fw::nn::paper_arch(8).forward_macs());
static_assert(WorkModel::of(fw::nn::authors_arch(8)).forward_macs ==
              fw::nn::authors_arch(8).forward_macs());

}  // namespace bcnav::tools::bench
