// The packed sample store of bcnav-train (sample_set.hpp).
#include "tools/train/sample_set.hpp"

#include <algorithm>
#include <stdexcept>

namespace bcnav::tools::train {

SampleSet::SampleSet(int side, int cells)
    : side_(side),
      cells_(cells),
      frame_bytes_(static_cast<std::size_t>(side) * static_cast<std::size_t>(side) * 3) {
  if (side < 1 || cells < 1) {
    throw std::invalid_argument("SampleSet: side " + std::to_string(side) + " and cells " +
                                std::to_string(cells) + " must be at least 1");
  }
}

int SampleSet::world_index(const std::string& name) {
  const auto it = std::find(worlds_.begin(), worlds_.end(), name);
  if (it != worlds_.end()) return static_cast<int>(it - worlds_.begin());
  worlds_.push_back(name);
  return static_cast<int>(worlds_.size()) - 1;
}

void SampleSet::add(std::span<const std::uint8_t> frame, std::span<const float> labels, int world,
                    double t_s) {
  if (frame.size() != frame_bytes_ || labels.size() != static_cast<std::size_t>(cells_)) {
    throw std::invalid_argument("SampleSet::add: a frame of " + std::to_string(frame.size()) +
                                " bytes and " + std::to_string(labels.size()) +
                                " labels (the set holds " + std::to_string(frame_bytes_) +
                                " bytes and " + std::to_string(cells_) + " labels)");
  }
  if (world < 0 || world >= static_cast<int>(worlds_.size())) {
    throw std::invalid_argument("SampleSet::add: world index " + std::to_string(world) +
                                " was never named");
  }
  frames_.insert(frames_.end(), frame.begin(), frame.end());
  labels_.insert(labels_.end(), labels.begin(), labels.end());
  world_.push_back(world);
  t_s_.push_back(t_s);
}

std::span<const std::uint8_t> SampleSet::frame(std::size_t i) const {
  return std::span<const std::uint8_t>(frames_).subspan(i * frame_bytes_, frame_bytes_);
}

std::span<const float> SampleSet::labels(std::size_t i) const {
  const auto c = static_cast<std::size_t>(cells_);
  return std::span<const float>(labels_).subspan(i * c, c);
}

std::vector<int> SampleSet::counts_per_world() const {
  std::vector<int> counts(worlds_.size(), 0);
  for (const int w : world_) ++counts[static_cast<std::size_t>(w)];
  return counts;
}

}  // namespace bcnav::tools::train
