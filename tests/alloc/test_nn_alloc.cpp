// After construction a Network performs no heap allocation: not in forward, int8 forward,
// training, the int8 refresh or the weight hand-over, with or without worker threads. The
// allocator is interposed (support/alloc_counter.cpp), so any operator new in this process,
// in any thread, is counted.
#include <gtest/gtest.h>

#include <vector>

#include "firmware_like/nn/convnet/convnet.hpp"
#include "firmware_like/nn/network.hpp"
#include "tests/support/alloc_counter.hpp"

namespace bcnav::fw::nn {
namespace {

template <Arch A>
void expect_no_allocation_after_start_up(int threads) {
  NetworkOptions o;
  o.threads = threads;
  const std::size_t at_start = test::heap_allocations();
  Network<A> learner(o);
  // The counter sees this process's allocations: making a network takes its arena and threads.
  ASSERT_GT(test::heap_allocations(), at_start);
  Network<A> inference(o);
  std::vector<std::uint8_t> image(A.input_size());
  for (std::size_t i = 0; i < image.size(); ++i) image[i] = static_cast<std::uint8_t>(i * 7 % 251);
  std::vector<float> target(A.out, 0.25f);
  std::vector<float> out(A.out);
  learner.forward(image, out);  // calibrates, so refresh_int8 has ranges

  const std::size_t before = test::heap_allocations();
  for (int i = 0; i < 2; ++i) {
    learner.forward(image, out);
    learner.train(image, target);
    learner.refresh_int8();
    learner.forward_int8(image, out);
    inference.copy_weights_from(learner);
    inference.refresh_int8();
    inference.forward_int8(image, out);
  }
  EXPECT_EQ(test::heap_allocations() - before, 0u) << "threads " << threads;
}

TEST(NetworkAllocation, SmallNetworkOneThread) {
  expect_no_allocation_after_start_up<small_arch(8)>(1);
}
TEST(NetworkAllocation, SmallNetworkTwoThreads) {
  expect_no_allocation_after_start_up<small_arch(8)>(2);
}
TEST(NetworkAllocation, PaperNetworkTwoThreads) {
  expect_no_allocation_after_start_up<paper_arch(12)>(2);
}
TEST(NetworkAllocation, AuthorsNetworkOneThread) {
  expect_no_allocation_after_start_up<authors_arch(24)>(1);
}

// The ConvNet: minibatch training (every optimizer, weight averaging on), float and int8
// inference, the int8 refresh and the hand-over.
TEST(NetworkAllocation, ConvNet) {
  for (const auto kind :
       {OptimizerKind::kSgdNesterov, OptimizerKind::kAdam, OptimizerKind::kAdamW}) {
    ConvNetOptions o;
    o.batch = 8;
    o.optimizer.kind = kind;
    o.optimizer.ema = 0.99f;
    o.optimizer.schedule = LrSchedule::kCosine;
    o.optimizer.total_steps = 100;
    const ConvNetArch a = conv_arch(8);
    ConvNet learner(a, o), inference(a, o);
    std::vector<std::uint8_t> images(a.input_size() * 8);
    for (std::size_t i = 0; i < images.size(); ++i)
      images[i] = static_cast<std::uint8_t>(i * 13 % 251);
    std::vector<float> targets(8 * 8, 0.25f), out(8);
    const auto one = std::span<const std::uint8_t>(images).first(a.input_size());
    learner.forward(one, out);
    const std::size_t before = test::heap_allocations();
    for (int i = 0; i < 2; ++i) {
      learner.train_batch(images, targets, 8);
      learner.train_batch(std::span<const std::uint8_t>(images).first(3 * a.input_size()),
                          std::span<const float>(targets).first(24), 3);
      learner.forward(one, out);
      learner.refresh_int8();
      learner.forward_int8(one, out);
      inference.copy_weights_from(learner);
      inference.forward(one, out);
    }
    EXPECT_EQ(test::heap_allocations() - before, 0u) << to_string(kind);
  }
}

}  // namespace
}  // namespace bcnav::fw::nn
