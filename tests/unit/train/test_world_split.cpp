// The validation split by world: a held-out world has no sample in training, the choice by
// fraction is seeded, and unknown names are refused with the known ones listed.
#include <gtest/gtest.h>

#include <set>

#include "tools/train/input_error.hpp"
#include "tools/train/world_split.hpp"

namespace bcnav::tools::train {
namespace {

// 4 worlds with 3, 5, 2 and 4 samples, interleaved.
SampleSet four_worlds() {
  SampleSet set(2, 8);
  const std::vector<std::string> names = {"a", "b", "c", "d"};
  for (const auto& n : names) set.world_index(n);
  const int pattern[] = {0, 1, 1, 2, 3, 0, 1, 3, 2, 1, 0, 3, 1, 3};
  std::vector<std::uint8_t> frame(set.frame_bytes());
  std::vector<float> labels(8, 0.5f);
  double t = 0;
  for (const int w : pattern) set.add(frame, labels, w, t += 0.1);
  return set;
}

void expect_no_leak(const SampleSet& set, const WorldSplit& split) {
  const std::set<std::string> held(split.val_worlds.begin(), split.val_worlds.end());
  for (const int i : split.train) {
    EXPECT_FALSE(held.contains(
        set.worlds()[static_cast<std::size_t>(set.world(static_cast<std::size_t>(i)))]))
        << "training sample " << i << " is from a validation world";
  }
  for (const int i : split.val) {
    EXPECT_TRUE(held.contains(
        set.worlds()[static_cast<std::size_t>(set.world(static_cast<std::size_t>(i)))]));
  }
  EXPECT_EQ(split.train.size() + split.val.size(), set.size());
  std::set<int> all(split.train.begin(), split.train.end());
  all.insert(split.val.begin(), split.val.end());
  EXPECT_EQ(all.size(), set.size()) << "every sample in exactly one part";
}

TEST(WorldSplit, NamedWorldsAreHeldOutWhole) {
  const SampleSet set = four_worlds();
  const WorldSplit split = split_by_world(set, {"d", "b"}, 0.0, 1);
  EXPECT_EQ(split.val_worlds, (std::vector<std::string>{"b", "d"}));
  EXPECT_EQ(split.val.size(), 9u);
  EXPECT_EQ(split.train.size(), 5u);
  expect_no_leak(set, split);
}

TEST(WorldSplit, NoValidationByDefault) {
  const SampleSet set = four_worlds();
  const WorldSplit split = split_by_world(set, {}, 0.0, 1);
  EXPECT_TRUE(split.val.empty());
  EXPECT_EQ(split.train.size(), set.size());
}

TEST(WorldSplit, AFractionOfWorldsChosenBySeed) {
  const SampleSet set = four_worlds();
  std::set<std::vector<std::string>> choices;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const WorldSplit split = split_by_world(set, {}, 0.5, seed);
    ASSERT_EQ(split.val_worlds.size(), 2u);
    expect_no_leak(set, split);
    EXPECT_EQ(split_by_world(set, {}, 0.5, seed).val_worlds, split.val_worlds) << "deterministic";
    choices.insert(split.val_worlds);
  }
  EXPECT_GT(choices.size(), 1u) << "the seed changes the choice";
  // At least one world, never all of them.
  EXPECT_EQ(split_by_world(set, {}, 0.01, 3).val_worlds.size(), 1u);
  EXPECT_EQ(split_by_world(set, {}, 0.95, 3).val_worlds.size(), 3u);
}

TEST(WorldSplit, RefusesUnknownWorldsAndImpossibleFractions) {
  const SampleSet set = four_worlds();
  try {
    split_by_world(set, {"a", "train_nowhere"}, 0.0, 1);
    FAIL() << "an unknown world was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("train_nowhere"), std::string::npos) << what;
    EXPECT_NE(what.find("a, b, c, d"), std::string::npos) << what;
  }
  EXPECT_THROW(split_by_world(set, {"a"}, 0.5, 1), InputError);
  SampleSet one(2, 8);
  one.world_index("only");
  std::vector<std::uint8_t> frame(one.frame_bytes());
  one.add(frame, std::vector<float>(8, 0.0f), 0, 0.0);
  EXPECT_THROW(split_by_world(one, {}, 0.5, 1), InputError);
}

}  // namespace
}  // namespace bcnav::tools::train
