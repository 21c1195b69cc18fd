// The online learner's replay buffer: a fixed number of (frame, cells) samples kept in memory
// allocated once, so the learner can train on a mix of old and new experience instead of only
// the newest frame, and a file format so that memory survives from one run to the next.
//
// Two replacement rules:
//   ring       the newest `capacity` frames; add() writes slot (seen - 1) mod capacity
//              (after a load into another capacity: see load());
//   reservoir  a uniform sample of every frame offered (Vitter's algorithm R): the first
//              `capacity` fill the slots; the n-th offer after that replaces a slot chosen
//              uniformly with probability capacity / n, else is skipped. Frames of worlds
//              driven long ago stay represented in proportion to the time spent there.
// The buffer's own generator (seeded from ReplayConfig::seed) makes the reservoir's choices.
//
// The file (all fields little-endian):
//   offset  size  field
//   0       8     magic "BCNRPLY1"
//   8       4     format version (1), u32
//   12      4     header size (96), u32
//   16      8     frame_bytes, u64
//   24      4     cells, i32
//   28      4     capacity, i32
//   32      4     rule, u32 (0 ring, 1 reservoir)
//   36      4     size (frames stored), i32
//   40      8     seen (frames offered), u64
//   48      4     cursor (the ring's next slot), i32
//   52      4     newest (slot of the last stored add, -1 if none), i32
//   56      32    the generator's state, 4 x u64
//   88      4     reserved (0)
//   92      4     CRC-32 of bytes 0..91
//   96      ...   size frames of frame_bytes, slot order; then size x cells float32, slot order
//   end-4   4     CRC-32 (as zlib) of every byte before it
// Only the stored frames are written (a file of a half-full buffer is half as big).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "firmware_like/nn/rng.hpp"

namespace bcnav::fw::learn {

enum class ReplayRule : std::uint8_t { kRing, kReservoir };

const char* to_string(ReplayRule rule);                              // "ring", "reservoir"
std::optional<ReplayRule> parse_replay_rule(std::string_view text);  // the same names

struct ReplayConfig {
  int capacity = 2000;
  ReplayRule rule = ReplayRule::kReservoir;
  std::uint64_t seed = 1;
};

class ReplayBuffer {
 public:
  static constexpr int kMaxCells = 24;

  // Allocates capacity * (frame_bytes + cells floats) once, here. Throws std::invalid_argument
  // for capacity < 1, frame_bytes == 0, cells < 1 or > 24, or a size that overflows.
  ReplayBuffer(const ReplayConfig& config, std::size_t frame_bytes, int cells);

  // Stores a copy (ring: overwrites the oldest when full; reservoir: when full, replaces a
  // random slot with probability capacity/seen). Returns the slot written or -1 (reservoir
  // skipped it). Throws std::invalid_argument on a size mismatch. No allocation.
  int add(std::span<const std::uint8_t> rgb, std::span<const float> cells);

  int size() const { return size_; }  // frames stored (<= capacity)
  int capacity() const { return capacity_; }
  std::uint64_t seen() const { return seen_; }  // frames offered since creation (persisted)
  std::size_t frame_bytes() const { return frame_bytes_; }
  int cells() const { return cells_; }
  ReplayRule rule() const { return rule_; }

  // The stored frame and cells of a slot in [0, size()); std::out_of_range otherwise.
  std::span<const std::uint8_t> frame(int slot) const;
  std::span<const float> target(int slot) const;

  int newest() const { return newest_; }  // slot of the last add() that was stored, -1 if none
  // A uniform slot in [0, size()) (next() mod size: the bias is below size / 2^64). Throws
  // std::logic_error on an empty buffer.
  int sample(nn::Rng& rng) const;
  std::size_t memory_bytes() const;  // what it holds: capacity * (frame_bytes + 4 * cells)

  // Writes PATH.tmp, then renames it to PATH (an interrupted save keeps the old file). Returns
  // a message naming the path and what failed, or nullopt.
  std::optional<std::string> save(const std::string& path) const;

  // Reads a file written by save(). Checks, in this order, and names the failed check and the
  // path: the file opens; the header is complete ("truncated at byte N"); the magic ("not a
  // replay file"); the version; the header CRC ("corrupt header (CRC)"); the header's values
  // agree with each other; frame size and cell count match this buffer ("holds 64x64 frames
  // (12288 bytes), this buffer takes 49152"); the file length ("truncated at byte N", or
  // trailing bytes); the CRC over everything ("corrupt (CRC)"). On any error the buffer is
  // unchanged (the kept data is read into new storage first).
  // On success: seen, the generator's state, and when the file's capacity equals this buffer's
  // every slot, the cursor and newest, so a reloaded buffer continues exactly as the saved
  // one would have. A file of another capacity is accepted silently and keeps min(capacity,
  // size) frames: a ring file its newest ones, oldest first from slot 0; a reservoir file its
  // first slots (a uniform sample is still one). The rule stays this buffer's own.
  std::optional<std::string> load(const std::string& path);

 private:
  std::size_t frame_bytes_;
  int cells_;
  int capacity_;
  ReplayRule rule_;
  nn::Rng rng_;
  std::vector<std::uint8_t> frames_;  // capacity * frame_bytes
  std::vector<float> targets_;        // capacity * cells
  int size_ = 0;
  int cursor_ = 0;  // the ring's next slot
  int newest_ = -1;
  std::uint64_t seen_ = 0;
};

}  // namespace bcnav::fw::learn
