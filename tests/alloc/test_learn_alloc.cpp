// After construction the learner's data path performs no heap allocation: adding to the replay
// buffer (filling and full, ring and reservoir), sampling and reading it, and augmenting with
// every operation on, in place and out of place, cells mirrored or not. The allocator is
// interposed (support/alloc_counter.cpp), so any allocation in this process is counted.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "firmware_like/learn/augment.hpp"
#include "firmware_like/learn/replay_buffer.hpp"
#include "tests/support/alloc_counter.hpp"

namespace bcnav::fw::learn {
namespace {

constexpr int kW = 64;
constexpr int kH = 64;
constexpr std::size_t kBytes = kW * kH * 3;

TEST(LearnAllocation, ReplayAndAugmentAllocateNothing) {
  AugmentConfig every;
  ASSERT_FALSE(parse_augment("flip=0.5,brightness=0.2,contrast=0.3,gamma=0.2,saturation=0.3,"
                             "hue=0.1,channel_shuffle=0.5,grayscale=0.2,noise=0.03",
                             every)
                   .has_value());
  const std::size_t at_start = test::heap_allocations();
  ReplayConfig ring_config;
  ring_config.capacity = 50;
  ring_config.rule = ReplayRule::kRing;
  ReplayBuffer ring(ring_config, kBytes, 8);
  ReplayConfig reservoir_config;
  reservoir_config.capacity = 50;
  ReplayBuffer reservoir(reservoir_config, kBytes, 8);
  ASSERT_GT(test::heap_allocations(), at_start);  // the counter sees the buffers' storage

  std::vector<std::uint8_t> frame(kBytes), augmented(kBytes);
  for (std::size_t i = 0; i < kBytes; ++i) frame[i] = static_cast<std::uint8_t>(i * 13 % 251);
  std::vector<float> cells(8, 0.5f), augmented_cells(8);
  nn::Rng rng(3);

  const std::size_t before = test::heap_allocations();
  for (int i = 0; i < 200; ++i) {  // fills both, then replaces
    frame[0] = static_cast<std::uint8_t>(i);
    cells[0] = static_cast<float>(i);
    ring.add(frame, cells);
    reservoir.add(frame, cells);
  }
  for (int i = 0; i < 64; ++i) {
    const int slot = reservoir.sample(rng);
    augment(every, rng, kW, kH, reservoir.frame(slot), augmented, reservoir.target(slot),
            augmented_cells, i % 2 == 0);
    augment(every, rng, kW, kH, augmented, augmented, augmented_cells, augmented_cells, true);
    const int other = ring.sample(rng);
    mirror_cells(ring.target(other), augmented_cells);
    const AugmentParams p = draw_augment(every, rng, true);
    apply_augment(p, rng, kW, kH, ring.frame(other), augmented);
  }
  EXPECT_EQ(test::heap_allocations() - before, 0u);
}

}  // namespace
}  // namespace bcnav::fw::learn
