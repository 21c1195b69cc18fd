// The MCAP record layer (https://mcap.dev/spec): opcodes, the file magic and little-endian
// field encoding and decoding. Decoding is bounds-checked everywhere: a Decoder that runs out
// of bytes sets a flag instead of reading past the end, so a damaged record is detected by
// its caller with one check after all fields are read.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace bcnav::mcap::detail {

inline constexpr std::array<std::uint8_t, 8> kMagic{0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
inline constexpr std::size_t kRecordHeader = 9;  // opcode (1) + content length (8)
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

// Appends fields to a byte buffer.
class Encoder {
 public:
  explicit Encoder(std::vector<std::uint8_t>& out) : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(v); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void bytes(std::span<const std::uint8_t> b) { out_.insert(out_.end(), b.begin(), b.end()); }
  void str(std::string_view s);  // uint32 length prefix
  void string_map(const std::map<std::string, std::string>& m);  // uint32 byte-length prefix
  // Starts a record: returns where its length goes, for end_record().
  std::size_t begin_record(Op op);
  void end_record(std::size_t length_at);
  // A uint32 byte-length prefix for an array or map: begin, append the entries, end.
  std::size_t begin_u32_length();
  void end_u32_length(std::size_t at);
  std::size_t size() const { return out_.size(); }

 private:
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::vector<std::uint8_t>& out_;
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

std::string hex32(std::uint32_t v);  // "0x1234abcd"

}  // namespace bcnav::mcap::detail
