// The MCAP record layer (https://mcap.dev/spec): opcodes, the file magic and little-endian
// field encoding and decoding. Decoding is bounds-checked everywhere: a Decoder that runs out
// of bytes sets a flag instead of reading past the end, so a damaged record is detected by
// its caller with one check after all fields are read.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace bcnav::mcap::detail {

inline constexpr std::array<std::uint8_t, 8> kMagic{0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
inline constexpr std::size_t kRecordHeader = 9;    // opcode (1) + content length (8)
inline constexpr std::size_t kFooterContent = 20;  // summary start, summary offset start, crc

enum class Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};
std::string_view op_name(std::uint8_t op);  // "Chunk", … or "unknown"

// The byte buffer of records, chunks and file reads. Unlike std::vector, resize() leaves new
// bytes uninitialised - these buffers are resized and then overwritten whole (a file read,
// compression or decompression output), and zeroing them would be one more pass over every
// chunk - and growing moves the contents with one memcpy. clear() keeps the capacity: a buffer
// reused chunk after chunk allocates only for a chunk larger than any before it.
class Bytes {
 public:
  Bytes() = default;
  Bytes(Bytes&& other) noexcept
      : data_(std::move(other.data_)),
        size_(std::exchange(other.size_, 0)),
        capacity_(std::exchange(other.capacity_, 0)) {}
  Bytes& operator=(Bytes&& other) noexcept {
    data_ = std::move(other.data_);
    size_ = std::exchange(other.size_, 0);
    capacity_ = std::exchange(other.capacity_, 0);
    return *this;
  }

  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }
  bool empty() const { return size_ == 0; }
  std::uint8_t* data() { return data_.get(); }
  const std::uint8_t* data() const { return data_.get(); }
  std::uint8_t* begin() { return data(); }
  std::uint8_t* end() { return data() + size_; }
  const std::uint8_t* begin() const { return data(); }
  const std::uint8_t* end() const { return data() + size_; }
  std::uint8_t& operator[](std::size_t i) { return data_[i]; }
  std::uint8_t operator[](std::size_t i) const { return data_[i]; }

  void clear() { size_ = 0; }
  // Capacity for exactly `n` bytes, if it has less.
  void reserve(std::size_t n) {
    if (n <= capacity_) return;
    std::unique_ptr<std::uint8_t[]> grown(new std::uint8_t[n]);  // not zeroed
    if (size_ != 0) std::memcpy(grown.get(), data_.get(), size_);
    data_ = std::move(grown);
    capacity_ = n;
  }
  // Capacity for at least `n` bytes; if it must grow, to twice the old capacity but not past
  // `most` (>= n). Bytes a capacity holds in reserve are never written, so never touched:
  // they cost address space, not memory.
  void grow_to(std::size_t n, std::size_t most) {
    if (n > capacity_) reserve(std::max(n, std::min(2 * capacity_, most)));
  }
  void resize(std::size_t n) {
    reserve(n);
    size_ = n;
  }
  void push_back(std::uint8_t v) {
    if (size_ == capacity_) reserve(grown(1));
    data_[size_++] = v;
  }
  void append(std::span<const std::uint8_t> b) {
    if (b.empty()) return;
    if (b.size() > capacity_ - size_) reserve(grown(b.size()));
    std::memcpy(data_.get() + size_, b.data(), b.size());
    size_ += b.size();
  }

 private:
  // Doubling when appending, so appends stay amortised O(1).
  std::size_t grown(std::size_t more) const { return std::max(size_ + more, 2 * capacity_); }

  std::unique_ptr<std::uint8_t[]> data_;
  std::size_t size_ = 0;
  std::size_t capacity_ = 0;
};

// Appends fields to a byte buffer.
class Encoder {
 public:
  explicit Encoder(Bytes& out) : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(v); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void bytes(std::span<const std::uint8_t> b) { out_.append(b); }
  void str(std::string_view s);                                  // uint32 length prefix
  void string_map(const std::map<std::string, std::string>& m);  // uint32 byte-length prefix
  // Starts a record: returns where its length goes, for end_record().
  std::size_t begin_record(Op op);
  void end_record(std::size_t length_at);
  // A uint32 byte-length prefix for an array or map: begin, append the entries, end.
  std::size_t begin_u32_length();
  void end_u32_length(std::size_t at);
  // Overwrites the uint64 at `at`, already appended: a length known only later.
  void set_u64(std::size_t at, std::uint64_t v);
  std::size_t size() const { return out_.size(); }

 private:
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  Bytes& out_;
};

// Reads fields from a span; never reads out of bounds. After a failed read, ok() is false and
// every further read returns zero/empty.
class Decoder {
 public:
  explicit Decoder(std::span<const std::uint8_t> in) : in_(in) {}
  std::uint8_t u8() { return static_cast<std::uint8_t>(le(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(le(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(le(4)); }
  std::uint64_t u64() { return le(8); }
  std::string str();
  std::span<const std::uint8_t> bytes(std::uint64_t n);
  std::span<const std::uint8_t> rest();  // everything not yet read
  std::map<std::string, std::string> string_map();
  bool ok() const { return ok_; }
  bool at_end() const { return pos_ == in_.size(); }
  std::size_t pos() const { return pos_; }
  std::size_t remaining() const { return in_.size() - pos_; }

 private:
  std::uint64_t le(int n);
  std::span<const std::uint8_t> in_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

std::uint32_t crc32_update(std::uint32_t crc, std::span<const std::uint8_t> bytes);
inline std::uint32_t crc32_of(std::span<const std::uint8_t> bytes) {
  return crc32_update(0, bytes);
}
// The CRC of A followed by B from crc(A), crc(B) and B's length, exactly (zlib's
// crc32_combine): bytes whose CRC is known already are not run through the CRC again.
std::uint32_t crc32_append(std::uint32_t crc_a, std::uint32_t crc_b, std::uint64_t length_b);

std::string hex32(std::uint32_t v);  // "0x1234abcd"

}  // namespace bcnav::mcap::detail
