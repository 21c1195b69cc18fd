// Field encoding of MCAP records: little-endian integers, uint32-prefixed strings and
// uint32-byte-length-prefixed maps, and the CRC32 (zlib's polynomial is MCAP's).
#include "idl/mcap/records.hpp"

#include <zlib.h>

#include <cstdio>
#include <limits>

namespace bcnav::mcap::detail {

std::string_view op_name(std::uint8_t op) {
  static constexpr std::string_view kNames[] = {
      "unknown",  "Header",        "Footer",        "Schema",     "Channel",         "Message",
      "Chunk",    "MessageIndex",  "ChunkIndex",    "Attachment", "AttachmentIndex", "Statistics",
      "Metadata", "MetadataIndex", "SummaryOffset", "DataEnd"};
  return op < std::size(kNames) ? kNames[op] : kNames[0];
}

void Encoder::str(std::string_view s) {
  u32(static_cast<std::uint32_t>(s.size()));
  out_.append({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()});
}

void Encoder::string_map(const std::map<std::string, std::string>& m) {
  const std::size_t at = begin_u32_length();
  for (const auto& [k, v] : m) {
    str(k);
    str(v);
  }
  end_u32_length(at);
}

std::size_t Encoder::begin_record(Op op) {
  u8(static_cast<std::uint8_t>(op));
  const std::size_t at = out_.size();
  u64(0);
  return at;
}

void Encoder::end_record(std::size_t length_at) {
  set_u64(length_at, out_.size() - length_at - 8);
}

void Encoder::set_u64(std::size_t at, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out_[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}

std::size_t Encoder::begin_u32_length() {
  const std::size_t at = out_.size();
  u32(0);
  return at;
}

void Encoder::end_u32_length(std::size_t at) {
  const std::uint64_t n = out_.size() - at - 4;
  for (int i = 0; i < 4; ++i) out_[at + i] = static_cast<std::uint8_t>(n >> (8 * i));
}

std::uint64_t Decoder::le(int n) {
  if (!ok_ || remaining() < static_cast<std::size_t>(n)) {
    ok_ = false;
    return 0;
  }
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(in_[pos_ + i]) << (8 * i);
  pos_ += static_cast<std::size_t>(n);
  return v;
}

std::span<const std::uint8_t> Decoder::bytes(std::uint64_t n) {
  if (!ok_ || n > remaining()) {
    ok_ = false;
    return {};
  }
  auto b = in_.subspan(pos_, static_cast<std::size_t>(n));
  pos_ += static_cast<std::size_t>(n);
  return b;
}

std::span<const std::uint8_t> Decoder::rest() {
  return bytes(remaining());
}

std::string Decoder::str() {
  const auto b = bytes(u32());
  return {reinterpret_cast<const char*>(b.data()), b.size()};
}

std::map<std::string, std::string> Decoder::string_map() {
  std::map<std::string, std::string> m;
  Decoder entries(bytes(u32()));
  while (ok_ && entries.ok() && !entries.at_end()) {
    std::string k = entries.str();
    std::string v = entries.str();
    if (entries.ok()) m.emplace(std::move(k), std::move(v));
  }
  if (!entries.ok()) ok_ = false;
  return m;
}

std::uint32_t crc32_update(std::uint32_t crc, std::span<const std::uint8_t> bytes) {
  // zlib takes uInt lengths: feed very large spans in pieces.
  std::size_t done = 0;
  while (done < bytes.size()) {
    const std::size_t n =
        std::min<std::size_t>(bytes.size() - done, std::numeric_limits<uInt>::max());
    crc = static_cast<std::uint32_t>(
        ::crc32(crc, reinterpret_cast<const Bytef*>(bytes.data() + done), static_cast<uInt>(n)));
    done += n;
  }
  return crc;
}

std::uint32_t crc32_append(std::uint32_t crc_a, std::uint32_t crc_b, std::uint64_t length_b) {
  // Chunks and records are far below 2^63 bytes; a 32-bit z_off_t could not hold their sizes.
  static_assert(sizeof(z_off_t) >= sizeof(std::uint64_t), "zlib without 64-bit offsets");
  return static_cast<std::uint32_t>(::crc32_combine(crc_a, crc_b, static_cast<z_off_t>(length_b)));
}

std::string hex32(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08x", v);
  return buf;
}

}  // namespace bcnav::mcap::detail
