// The by-world validation split (world_split.hpp).
#include "tools/train/world_split.hpp"

#include <algorithm>
#include <cmath>

#include "firmware_like/nn/rng.hpp"
#include "tools/train/input_error.hpp"

namespace bcnav::tools::train {

WorldSplit split_by_world(const SampleSet& set, const std::vector<std::string>& val_worlds,
                          double val_fraction, std::uint64_t seed) {
  const std::vector<std::string>& worlds = set.worlds();
  std::string known;
  for (const auto& w : worlds) known += (known.empty() ? "" : ", ") + w;
  if (!val_worlds.empty() && val_fraction > 0.0) {
    throw InputError("--val-worlds and --val-fraction: give one or the other");
  }
  if (!(val_fraction >= 0.0 && val_fraction < 1.0)) {
    throw InputError("--val-fraction " + std::to_string(val_fraction) + ": must be in [0, 1)");
  }
  std::vector<bool> held(worlds.size(), false);
  for (const std::string& name : val_worlds) {
    const auto it = std::find(worlds.begin(), worlds.end(), name);
    if (it == worlds.end()) {
      throw InputError("--val-worlds: no samples of a world '" + name + "' (worlds: " + known +
                       ")");
    }
    held[static_cast<std::size_t>(it - worlds.begin())] = true;
  }
  if (val_worlds.empty() && val_fraction > 0.0) {
    const int n = static_cast<int>(worlds.size());
    if (n < 2) {
      throw InputError("--val-fraction needs samples of at least two worlds (worlds: " + known +
                       ")");
    }
    const int k = std::clamp(static_cast<int>(std::lround(val_fraction * n)), 1, n - 1);
    // A seeded shuffle of the names in sorted order, so the choice does not depend on the order
    // the inputs were given in.
    std::vector<std::string> order = worlds;
    std::sort(order.begin(), order.end());
    fw::nn::Rng rng(seed ^ 0x76616C5F776F726CULL);
    for (int i = n - 1; i > 0; --i) {
      const auto j = static_cast<int>(rng.next() % static_cast<std::uint64_t>(i + 1));
      std::swap(order[static_cast<std::size_t>(i)], order[static_cast<std::size_t>(j)]);
    }
    for (int i = 0; i < k; ++i) {
      const auto it = std::find(worlds.begin(), worlds.end(), order[static_cast<std::size_t>(i)]);
      held[static_cast<std::size_t>(it - worlds.begin())] = true;
    }
  }
  WorldSplit split;
  for (std::size_t w = 0; w < worlds.size(); ++w) {
    if (held[w]) split.val_worlds.push_back(worlds[w]);
  }
  for (std::size_t i = 0; i < set.size(); ++i) {
    (held[static_cast<std::size_t>(set.world(i))] ? split.val : split.train)
        .push_back(static_cast<int>(i));
  }
  return split;
}

}  // namespace bcnav::tools::train
