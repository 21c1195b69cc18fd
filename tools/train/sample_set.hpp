// The training data of bcnav-train: (camera frame, labels) pairs as the controller would have
// formed them, each remembering the world it was recorded in (the validation split is by
// world). Frames are packed back to back at the network's input size, labels likewise, so a
// minibatch is a gather of fixed-size rows.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace bcnav::tools::train {

class SampleSet {
 public:
  SampleSet(int side, int cells);

  int side() const { return side_; }    // frames are side x side x 3 (RGB8)
  int cells() const { return cells_; }  // labels per sample
  std::size_t frame_bytes() const { return frame_bytes_; }
  std::size_t size() const { return world_.size(); }

  // The index of `name`, added when new.
  int world_index(const std::string& name);
  const std::vector<std::string>& worlds() const { return worlds_; }

  // Appends one sample (frame: frame_bytes(), labels: cells()). Throws std::invalid_argument on
  // other sizes or an unknown world index.
  void add(std::span<const std::uint8_t> frame, std::span<const float> labels, int world,
           double t_s);

  std::span<const std::uint8_t> frame(std::size_t i) const;
  std::span<const float> labels(std::size_t i) const;
  int world(std::size_t i) const { return world_[i]; }
  double t_s(std::size_t i) const { return t_s_[i]; }
  // Samples per world, indexed like worlds().
  std::vector<int> counts_per_world() const;

 private:
  int side_;
  int cells_;
  std::size_t frame_bytes_;
  std::vector<std::string> worlds_;
  std::vector<std::uint8_t> frames_;
  std::vector<float> labels_;
  std::vector<int> world_;
  std::vector<double> t_s_;
};

}  // namespace bcnav::tools::train
