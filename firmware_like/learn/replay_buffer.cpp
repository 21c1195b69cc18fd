// The replay buffer: storage and the two replacement rules, and its file (format in the
// header).
#include "firmware_like/learn/replay_buffer.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "firmware_like/nn/weights_file.hpp"

namespace bcnav::fw::learn {
namespace {

static_assert(std::endian::native == std::endian::little,
              "the replay file stores floats as the host's bytes: a big-endian host needs a swap");

constexpr char kMagic[8] = {'B', 'C', 'N', 'R', 'P', 'L', 'Y', '1'};
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kHeaderSize = 96;
constexpr std::size_t kHeaderCrcAt = 92;

// The CRC-32 every bcnav file uses (nn/weights_file.hpp), over raw bytes.
std::uint32_t crc32(const void* data, std::size_t n, std::uint32_t crc = 0) {
  return nn::crc32({static_cast<const std::uint8_t*>(data), n}, crc);
}

struct Header {
  std::uint8_t bytes[kHeaderSize] = {};
  template <typename T>
  void put(std::size_t at, T v) {
    static_assert(std::is_integral_v<T>);
    using U = std::make_unsigned_t<T>;
    const U u = static_cast<U>(v);
    for (std::size_t i = 0; i < sizeof(T); ++i) {
      bytes[at + i] = static_cast<std::uint8_t>(u >> (8 * i));
    }
  }
  template <typename T>
  T get(std::size_t at) const {
    using U = std::make_unsigned_t<T>;
    U u = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) u |= static_cast<U>(U(bytes[at + i]) << (8 * i));
    return static_cast<T>(u);
  }
};

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

std::string frames_of(std::size_t bytes) {
  if (bytes % 3 == 0) {
    const auto side =
        static_cast<std::size_t>(std::lround(std::sqrt(static_cast<double>(bytes / 3))));
    if (side * side * 3 == bytes) {
      return std::to_string(side) + "x" + std::to_string(side) + " frames (" +
             std::to_string(bytes) + " bytes)";
    }
  }
  return "frames of " + std::to_string(bytes) + " bytes";
}

}  // namespace

const char* to_string(ReplayRule rule) {
  switch (rule) {
    case ReplayRule::kRing:
      return "ring";
    case ReplayRule::kReservoir:
      return "reservoir";
  }
  return "?";
}

std::optional<ReplayRule> parse_replay_rule(std::string_view text) {
  if (text == "ring") return ReplayRule::kRing;
  if (text == "reservoir") return ReplayRule::kReservoir;
  return std::nullopt;
}

ReplayBuffer::ReplayBuffer(const ReplayConfig& config, std::size_t frame_bytes, int cells)
    : frame_bytes_(frame_bytes),
      cells_(cells),
      capacity_(config.capacity),
      rule_(config.rule),
      rng_(config.seed) {
  if (config.capacity < 1) {
    throw std::invalid_argument("replay buffer: capacity " + std::to_string(config.capacity) +
                                " (at least 1)");
  }
  if (frame_bytes == 0) throw std::invalid_argument("replay buffer: frame size 0 bytes");
  if (cells < 1 || cells > kMaxCells) {
    throw std::invalid_argument("replay buffer: " + std::to_string(cells) +
                                " cells per frame (1 to " + std::to_string(kMaxCells) + ")");
  }
  const auto n = static_cast<std::size_t>(config.capacity);
  if (frame_bytes > std::numeric_limits<std::size_t>::max() / 2 / n) {
    throw std::invalid_argument("replay buffer: " + std::to_string(n) + " frames of " +
                                std::to_string(frame_bytes) + " bytes do not fit in memory");
  }
  if (config.rule != ReplayRule::kRing && config.rule != ReplayRule::kReservoir) {
    throw std::invalid_argument("replay buffer: unknown rule " +
                                std::to_string(static_cast<int>(config.rule)));
  }
  frames_.assign(n * frame_bytes, 0);
  targets_.assign(n * static_cast<std::size_t>(cells), 0.0f);
}

int ReplayBuffer::add(std::span<const std::uint8_t> rgb, std::span<const float> cells) {
  if (rgb.size() != frame_bytes_) {
    throw std::invalid_argument("replay buffer: frame of " + std::to_string(rgb.size()) +
                                " bytes, the buffer holds " + std::to_string(frame_bytes_));
  }
  if (cells.size() != static_cast<std::size_t>(cells_)) {
    throw std::invalid_argument("replay buffer: " + std::to_string(cells.size()) +
                                " cells, the buffer holds " + std::to_string(cells_));
  }
  ++seen_;
  int slot;
  if (size_ < capacity_) {
    slot = size_;  // filling: the cursor is the size
    ++size_;
    cursor_ = size_ % capacity_;
  } else if (rule_ == ReplayRule::kRing) {
    slot = cursor_;
    cursor_ = (cursor_ + 1) % capacity_;
  } else {
    const std::uint64_t j = rng_.next() % seen_;
    if (j >= static_cast<std::uint64_t>(capacity_)) return -1;
    slot = static_cast<int>(j);
  }
  const auto s = static_cast<std::size_t>(slot);
  std::memcpy(frames_.data() + s * frame_bytes_, rgb.data(), frame_bytes_);
  std::memcpy(targets_.data() + s * static_cast<std::size_t>(cells_), cells.data(),
              cells.size_bytes());
  newest_ = slot;
  return slot;
}

std::span<const std::uint8_t> ReplayBuffer::frame(int slot) const {
  if (slot < 0 || slot >= size_) {
    throw std::out_of_range("replay buffer: frame slot " + std::to_string(slot) + " of " +
                            std::to_string(size_) + " stored");
  }
  return {frames_.data() + static_cast<std::size_t>(slot) * frame_bytes_, frame_bytes_};
}

std::span<const float> ReplayBuffer::target(int slot) const {
  if (slot < 0 || slot >= size_) {
    throw std::out_of_range("replay buffer: target slot " + std::to_string(slot) + " of " +
                            std::to_string(size_) + " stored");
  }
  const auto n = static_cast<std::size_t>(cells_);
  return {targets_.data() + static_cast<std::size_t>(slot) * n, n};
}

int ReplayBuffer::sample(nn::Rng& rng) const {
  if (size_ == 0) throw std::logic_error("replay buffer: sample() from an empty buffer");
  return static_cast<int>(rng.next() % static_cast<std::uint64_t>(size_));
}

std::size_t ReplayBuffer::memory_bytes() const {
  return frames_.size() + targets_.size() * sizeof(float);
}

std::optional<std::string> ReplayBuffer::save(const std::string& path) const {
  Header h;
  std::memcpy(h.bytes, kMagic, sizeof kMagic);
  h.put<std::uint32_t>(8, kVersion);
  h.put<std::uint32_t>(12, static_cast<std::uint32_t>(kHeaderSize));
  h.put<std::uint64_t>(16, frame_bytes_);
  h.put<std::int32_t>(24, cells_);
  h.put<std::int32_t>(28, capacity_);
  h.put<std::uint32_t>(32, static_cast<std::uint32_t>(rule_));
  h.put<std::int32_t>(36, size_);
  h.put<std::uint64_t>(40, seen_);
  h.put<std::int32_t>(48, cursor_);
  h.put<std::int32_t>(52, newest_);
  const auto state = rng_.state();
  for (std::size_t i = 0; i < 4; ++i) h.put<std::uint64_t>(56 + 8 * i, state[i]);
  h.put<std::uint32_t>(88, 0);
  h.put<std::uint32_t>(kHeaderCrcAt, crc32(h.bytes, kHeaderCrcAt));

  const auto n = static_cast<std::size_t>(size_);
  const std::size_t frame_total = n * frame_bytes_;
  const std::size_t target_total = n * static_cast<std::size_t>(cells_) * sizeof(float);
  std::uint32_t crc = crc32(h.bytes, kHeaderSize);
  crc = crc32(frames_.data(), frame_total, crc);
  crc = crc32(targets_.data(), target_total, crc);
  Header tail;
  tail.put<std::uint32_t>(0, crc);

  const std::string tmp = path + ".tmp";
  {
    File f(std::fopen(tmp.c_str(), "wb"));
    if (!f) {
      return "replay file " + tmp + ": cannot be created (" + std::strerror(errno) + ")";
    }
    bool ok = std::fwrite(h.bytes, 1, kHeaderSize, f.get()) == kHeaderSize;
    ok = ok && std::fwrite(frames_.data(), 1, frame_total, f.get()) == frame_total;
    ok = ok && std::fwrite(targets_.data(), 1, target_total, f.get()) == target_total;
    ok = ok && std::fwrite(tail.bytes, 1, 4, f.get()) == 4;
    ok = std::fflush(f.get()) == 0 && ok;
    if (!ok) {
      std::remove(tmp.c_str());
      return "replay file " + tmp + ": write failed (disk full?)";
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    return "replay file " + path + ": cannot replace it with " + tmp + " (" + why + ")";
  }
  return std::nullopt;
}

std::optional<std::string> ReplayBuffer::load(const std::string& path) {
  const std::string where = "replay file " + path + ": ";
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) return where + "cannot be opened (" + std::strerror(errno) + ")";
  if (std::fseek(f.get(), 0, SEEK_END) != 0) return where + "cannot seek (not a file?)";
  const long end = std::ftell(f.get());
  if (end < 0) return where + "cannot tell its size";
  const auto length = static_cast<std::uint64_t>(end);
  std::rewind(f.get());

  Header h;
  const std::size_t got = std::fread(h.bytes, 1, kHeaderSize, f.get());
  if (std::memcmp(h.bytes, kMagic, std::min(got, sizeof kMagic)) != 0) {
    return where + "not a replay file (no BCNRPLY1 magic)";
  }
  if (got < kHeaderSize) {
    return where + "truncated at byte " + std::to_string(got) + " (inside the " +
           std::to_string(kHeaderSize) + "-byte header)";
  }
  const auto version = h.get<std::uint32_t>(8);
  if (version != kVersion) {
    return where + "format version " + std::to_string(version) + ", this build reads " +
           std::to_string(kVersion);
  }
  if (crc32(h.bytes, kHeaderCrcAt) != h.get<std::uint32_t>(kHeaderCrcAt)) {
    return where + "corrupt header (CRC)";
  }

  const auto header_size = h.get<std::uint32_t>(12);
  const auto file_frame_bytes = h.get<std::uint64_t>(16);
  const auto file_cells = h.get<std::int32_t>(24);
  const auto file_capacity = h.get<std::int32_t>(28);
  const auto file_rule = h.get<std::uint32_t>(32);
  const auto file_size = h.get<std::int32_t>(36);
  const auto file_seen = h.get<std::uint64_t>(40);
  const auto file_cursor = h.get<std::int32_t>(48);
  const auto file_newest = h.get<std::int32_t>(52);
  std::array<std::uint64_t, 4> state{};
  for (std::size_t i = 0; i < 4; ++i) state[i] = h.get<std::uint64_t>(56 + 8 * i);

  const auto inconsistent = [&](const std::string& what) {
    return where + "inconsistent header (" + what + ")";
  };
  if (header_size != kHeaderSize) {
    return inconsistent("header size " + std::to_string(header_size));
  }
  if (file_capacity < 1) return inconsistent("capacity " + std::to_string(file_capacity));
  if (file_size < 0 || file_size > file_capacity) {
    return inconsistent("size " + std::to_string(file_size) + " of capacity " +
                        std::to_string(file_capacity));
  }
  if (file_seen < static_cast<std::uint64_t>(file_size)) {
    return inconsistent(std::to_string(file_size) + " frames stored of " +
                        std::to_string(file_seen) + " seen");
  }
  if (file_cursor < 0 || file_cursor >= file_capacity ||
      (file_size < file_capacity && file_cursor != file_size)) {
    return inconsistent("cursor " + std::to_string(file_cursor) + " with " +
                        std::to_string(file_size) + " of " + std::to_string(file_capacity) +
                        " stored");
  }
  if (file_newest < -1 || file_newest >= file_size || (file_size == 0 && file_newest != -1)) {
    return inconsistent("newest slot " + std::to_string(file_newest) + " with " +
                        std::to_string(file_size) + " stored");
  }
  if (file_rule > static_cast<std::uint32_t>(ReplayRule::kReservoir)) {
    return inconsistent("unknown rule " + std::to_string(file_rule));
  }
  if (state[0] == 0 && state[1] == 0 && state[2] == 0 && state[3] == 0) {
    return inconsistent("generator state all zero");
  }
  if (file_frame_bytes != frame_bytes_) {
    return where + "holds " + frames_of(static_cast<std::size_t>(file_frame_bytes)) +
           ", this buffer takes " + std::to_string(frame_bytes_);
  }
  if (file_cells != cells_) {
    return where + "holds " + std::to_string(file_cells) + " cells per frame, this buffer takes " +
           std::to_string(cells_);
  }

  const auto stored = static_cast<std::size_t>(file_size);
  const std::size_t cell_bytes = static_cast<std::size_t>(cells_) * sizeof(float);
  const std::uint64_t expected = kHeaderSize + stored * frame_bytes_ + stored * cell_bytes + 4;
  if (length < expected) {
    return where + "truncated at byte " + std::to_string(length) + " (the header promises " +
           std::to_string(expected) + ")";
  }
  if (length > expected) {
    return where + std::to_string(length - expected) + " bytes of trailing data (the header " +
           "promises " + std::to_string(expected) + ")";
  }

  // Which file slot goes where: the same slots for the same capacity; else the kept ones.
  const int keep = std::min(capacity_, file_size);
  const bool same_capacity = file_capacity == capacity_;
  const bool ring_file = file_rule == static_cast<std::uint32_t>(ReplayRule::kRing);
  const int oldest = file_size < file_capacity ? 0 : file_cursor;
  const auto destination = [&](int i) -> int {
    if (same_capacity) return i;
    if (!ring_file) return i < keep ? i : -1;
    const int age = (i - oldest + file_size) % file_size;  // 0 = oldest
    const int first_kept = file_size - keep;
    return age >= first_kept ? age - first_kept : -1;
  };

  std::vector<std::uint8_t> frames(frames_.size(), 0);
  std::vector<float> targets(targets_.size(), 0.0f);
  std::vector<std::uint8_t> scratch(std::max(frame_bytes_, cell_bytes));
  std::uint32_t crc = crc32(h.bytes, kHeaderSize);
  std::uint64_t at = kHeaderSize;
  const auto read = [&](void* into, std::size_t n) -> bool {
    const std::size_t r = std::fread(into, 1, n, f.get());
    crc = crc32(into, r, crc);
    at += r;
    return r == n;
  };
  const auto changed = [&] {
    return where + "truncated at byte " + std::to_string(at) + " (changed while being read?)";
  };
  for (int i = 0; i < file_size; ++i) {
    const int d = destination(i);
    void* into = d >= 0 ? frames.data() + static_cast<std::size_t>(d) * frame_bytes_
                        : static_cast<void*>(scratch.data());
    if (!read(into, frame_bytes_)) return changed();
  }
  for (int i = 0; i < file_size; ++i) {
    const int d = destination(i);
    void* into = d >= 0 ? static_cast<void*>(targets.data() + static_cast<std::size_t>(d) *
                                                                  static_cast<std::size_t>(cells_))
                        : static_cast<void*>(scratch.data());
    if (!read(into, cell_bytes)) return changed();
  }
  const std::uint32_t computed = crc;
  Header tail;
  if (std::fread(tail.bytes, 1, 4, f.get()) != 4) return changed();
  if (computed != tail.get<std::uint32_t>(0)) return where + "corrupt (CRC)";

  frames_.swap(frames);
  targets_.swap(targets);
  size_ = keep;
  seen_ = file_seen;
  rng_.set_state(state);
  if (same_capacity) {
    cursor_ = file_cursor;
    newest_ = file_newest;
  } else {
    cursor_ = keep % capacity_;
    if (ring_file) {
      newest_ = keep - 1;
    } else {
      newest_ = file_newest < keep ? file_newest : -1;
    }
  }
  return std::nullopt;
}

}  // namespace bcnav::fw::learn
