// The validation split of bcnav-train, by world: a world is either trained on or held out, never
// both, so validation measures what the robot faces in a world it has not seen (its textures,
// its layout) rather than how well the network remembers neighbouring frames of one run.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tools/train/sample_set.hpp"

namespace bcnav::tools::train {

struct WorldSplit {
  std::vector<std::string> val_worlds;  // in the order of set.worlds()
  std::vector<int> train;               // sample indices, ascending
  std::vector<int> val;
};

// Holds out `val_worlds` (names of set.worlds()) or, when that is empty and val_fraction > 0,
// round(val_fraction x worlds) worlds (at least 1, at most all but one) drawn with `seed`.
// Neither: no validation. Throws InputError on an unknown world name (listing the known ones),
// on both ways given at once, and on a fraction outside [0, 1) or with fewer than two worlds.
WorldSplit split_by_world(const SampleSet& set, const std::vector<std::string>& val_worlds,
                          double val_fraction, std::uint64_t seed);

}  // namespace bcnav::tools::train
