// The MCAP writer: header, schemas/channels/metadata in the data section as they are added,
// messages in chunks (each followed by one MessageIndex per channel and flushed to the file at
// once), then on close DataEnd, the summary section, summary offsets and the footer.
// A write that fails (a full disk: ENOSPC, a short write) cuts the file back to the end of the
// last record it flushed whole and stops the writer: what is left reads as a recording that
// ends there, like one whose writer was killed (no summary, no footer).
#include <stdio_ext.h>  // __fpurge
#include <unistd.h>     // ftruncate

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "idl/mcap/compression.hpp"
#include "idl/mcap/mcap.hpp"
#include "idl/mcap/records.hpp"

namespace bcnav::mcap {

using detail::Encoder;
using detail::Op;

std::string_view name_of(Compression c) {
  switch (c) {
    case Compression::kNone:
      return "none";
    case Compression::kZstd:
      return "zstd";
    case Compression::kLz4:
      return "lz4";
  }
  return "none";
}

std::optional<Compression> parse_compression(std::string_view s) {
  for (Compression c : {Compression::kNone, Compression::kZstd, Compression::kLz4})
    if (s == name_of(c)) return c;
  return std::nullopt;
}

namespace {

struct ChunkIndexEntry {
  std::uint64_t start_ns = 0, end_ns = 0;
  std::uint64_t offset = 0, length = 0;
  std::map<std::uint16_t, std::uint64_t> index_offsets;
  std::uint64_t index_length = 0;
  std::uint64_t compressed = 0, uncompressed = 0;
};

struct MetadataIndexEntry {
  std::uint64_t offset = 0, length = 0;
  std::string name;
};

}  // namespace

struct Writer::Impl {
  std::string path;
  WriterOptions options;
  std::FILE* file = nullptr;
  bool closed = false;
  std::uint64_t offset = 0;    // bytes written to the file
  std::uint32_t data_crc = 0;  // CRC of every byte written before DataEnd
  // What the file holds for certain: its length and messages after the last successful flush.
  std::uint64_t flushed_offset = 0;
  std::uint64_t flushed_messages = 0;
  std::string failure;  // why writing stopped (set once); empty while it works

  std::vector<Schema> schemas;
  std::vector<Channel> channels;  // channels[i].id == i + 1
  std::vector<ChunkIndexEntry> chunk_index;
  std::vector<MetadataIndexEntry> metadata_index;
  std::map<std::uint16_t, std::uint64_t> channel_counts;
  std::uint64_t messages = 0;
  std::uint64_t start_ns = 0, end_ns = 0;

  // The open chunk: its uncompressed records and, per channel, (log time, offset) entries.
  // Both are emptied, not freed, when a chunk closes: the next chunk reuses their memory.
  // A channel without messages in a chunk has an empty list (and no MessageIndex).
  detail::Bytes chunk;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_entries;
  std::uint64_t chunk_start_ns = 0, chunk_end_ns = 0;
  // The chunk record being written (its header, a compressed chunk's data, the message
  // indexes after it), also reused.
  detail::Bytes record;
  detail::Compressor compressor;

  [[noreturn]] void fail(const char* what) {
    const int e = errno;
    throw Error(std::string(what) + " " + path + ": " + std::strerror(e));
  }

  // A write or flush failed: whatever part of the records since the last flush reached the
  // file is cut off (and what stdio still buffers discarded), so the file ends with the last
  // whole record; every later call throws the same error.
  [[noreturn]] void fail_writing() {
    const int e = errno;
    failure = "cannot write " + path + ": " + std::strerror(e != 0 ? e : EIO) + " (kept " +
              std::to_string(flushed_messages) + " messages, " + std::to_string(flushed_offset) +
              " bytes, up to the last complete chunk)";
    __fpurge(file);
    if (ftruncate(fileno(file), static_cast<off_t>(flushed_offset)) == 0) {
      std::fseek(file, static_cast<long>(flushed_offset), SEEK_SET);
    }
    offset = flushed_offset;
    throw Error(failure);
  }
  void check_writable() const {
    if (!failure.empty()) throw Error(failure);
    if (file == nullptr) throw Error("write to closed recording " + path);
  }

  // Appends bytes to the file; `crc` is their CRC when the caller has it already.
  void put(std::span<const std::uint8_t> bytes, bool data_section = true,
           std::optional<std::uint32_t> crc = std::nullopt) {
    check_writable();
    if (!bytes.empty() && std::fwrite(bytes.data(), 1, bytes.size(), file) != bytes.size())
      fail_writing();
    if (data_section) {
      data_crc = crc ? detail::crc32_append(data_crc, *crc, bytes.size())
                     : detail::crc32_update(data_crc, bytes);
    }
    offset += bytes.size();
  }

  void sync() {
    check_writable();
    if (std::fflush(file) != 0) fail_writing();
    flushed_offset = offset;
  }

  // Room for `n` more bytes in the open chunk. A chunk closes once it reaches chunk_bytes, so
  // it holds at most chunk_bytes - 1 plus the record that closes it. For limits up to 4 MiB
  // the buffer is reserved for that at once, with a quarter of chunk_bytes for the closing
  // record (a camera frame, in the recorder's 1 MiB chunks): it is neither grown nor copied
  // while a chunk fills, and as it is not zeroed, what a chunk closed early by its time span
  // does not reach is never touched. Larger limits double as the chunk fills. Either way it
  // keeps about the size of the largest chunk (1.25 MiB for 1 MiB chunks, unless a larger
  // record needs more).
  void reserve_chunk(std::size_t n) {
    constexpr std::uint64_t kReservedWhole = 4u << 20;
    constexpr std::uint64_t kMax = std::numeric_limits<std::size_t>::max();
    const std::uint64_t fits = options.chunk_bytes - 1;            // chunk_bytes >= 1
    const std::uint64_t most = fits > kMax - n ? kMax : fits + n;  // with this record
    if (fits <= kReservedWhole)
      chunk.reserve(static_cast<std::size_t>(std::max(most, fits + fits / 4)));
    else
      chunk.grow_to(chunk.size() + n, static_cast<std::size_t>(most));
  }

  void close_chunk() {
    if (chunk.empty()) return;
    std::uint64_t chunk_messages = 0;
    for (const auto& [channel, entries] : chunk_entries) chunk_messages += entries.size();
    const Compression c = options.compression;
    const bool stored = c == Compression::kNone;
    const std::string_view compression = detail::chunk_compression_name(c);
    const std::uint32_t chunk_crc = detail::crc32_of(chunk);
    // The record is reserved whole, so writing it never reallocates: the header, the
    // compressed data (a stored chunk's data is written straight from `chunk`) and one
    // MessageIndex (record header, channel id, array length, 16 bytes an entry) per channel.
    // An eighth to spare when it grows, so that the next chunk, a little larger, fits too.
    const std::size_t header = detail::kRecordHeader + 8 + 8 + 8 + 4 + 4 + compression.size() + 8;
    std::size_t indexes = 0;
    for (const auto& [channel, entries] : chunk_entries)
      if (!entries.empty()) indexes += detail::kRecordHeader + 2 + 4 + 16 * entries.size();
    const std::size_t room = stored ? 0 : detail::Compressor::bound(c, chunk.size());
    record.clear();
    const std::size_t need = header + room + indexes;
    if (need > record.capacity()) record.reserve(need + need / 8);

    Encoder e(record);
    const std::size_t len = e.begin_record(Op::kChunk);
    e.u64(chunk_start_ns);
    e.u64(chunk_end_ns);
    e.u64(chunk.size());
    e.u32(chunk_crc);
    e.str(compression);
    const std::size_t packed_at = e.size();
    e.u64(0);  // compressed size, below
    std::size_t packed = chunk.size();
    if (!stored) {
      record.resize(header + room);
      packed = compressor.compress(c, chunk, std::span(record).subspan(header, room));
      record.resize(header + packed);
    }
    e.set_u64(packed_at, packed);
    e.set_u64(len, header - detail::kRecordHeader + packed);
    const std::uint64_t chunk_length = header + packed;

    ChunkIndexEntry ix;
    ix.start_ns = chunk_start_ns;
    ix.end_ns = chunk_end_ns;
    ix.offset = offset;
    ix.length = chunk_length;
    ix.compressed = packed;
    ix.uncompressed = chunk.size();
    const std::size_t indexes_at = record.size();  // the file offset is offset + chunk_length
    for (auto& [channel, entries] : chunk_entries) {
      if (entries.empty()) continue;
      // Message indexes are sorted by log time (the spec's readers merge on it); stable so
      // equal times keep file order.
      std::stable_sort(entries.begin(), entries.end(),
                       [](const auto& a, const auto& b) { return a.first < b.first; });
      ix.index_offsets[channel] = offset + chunk_length + (record.size() - indexes_at);
      const std::size_t at = e.begin_record(Op::kMessageIndex);
      e.u16(channel);
      const std::size_t arr = e.begin_u32_length();
      for (const auto& [t, o] : entries) {
        e.u64(t);
        e.u64(o);
      }
      e.end_u32_length(arr);
      e.end_record(at);
    }
    ix.index_length = record.size() - indexes_at;
    const std::span<const std::uint8_t> all(record);
    if (stored) {
      // The chunk's bytes go to the file from where the messages were put, and the data
      // section CRC takes the chunk CRC over them instead of a second pass.
      put(all.first(header));
      put(chunk, true, chunk_crc);
      put(all.subspan(header));
    } else {
      put(all);
    }
    sync();  // a killed recorder loses at most the open chunk
    flushed_messages += chunk_messages;
    chunk_index.push_back(std::move(ix));
    chunk.clear();
    for (auto& [channel, entries] : chunk_entries) entries.clear();
  }

  void write_summary() {
    detail::Bytes out;
    Encoder e(out);
    const std::size_t at = e.begin_record(Op::kDataEnd);
    e.u32(data_crc);
    e.end_record(at);
    put(out);
    out.clear();

    const std::uint64_t summary_start = offset;
    struct Group {
      Op op;
      std::uint64_t start, length;
    };
    std::vector<Group> groups;
    auto group = [&](Op op, auto&& body) {
      const std::size_t begin = out.size();
      body();
      if (out.size() > begin) groups.push_back({op, summary_start + begin, out.size() - begin});
    };
    group(Op::kSchema, [&] {
      for (const Schema& s : schemas) encode_schema(e, s);
    });
    group(Op::kChannel, [&] {
      for (const Channel& c : channels) encode_channel(e, c);
    });
    group(Op::kStatistics, [&] {
      const std::size_t r = e.begin_record(Op::kStatistics);
      e.u64(messages);
      e.u16(static_cast<std::uint16_t>(schemas.size()));
      e.u32(static_cast<std::uint32_t>(channels.size()));
      e.u32(0);  // attachments
      e.u32(static_cast<std::uint32_t>(metadata_index.size()));
      e.u32(static_cast<std::uint32_t>(chunk_index.size()));
      e.u64(start_ns);
      e.u64(end_ns);
      const std::size_t m = e.begin_u32_length();
      for (const auto& [ch, n] : channel_counts) {
        e.u16(ch);
        e.u64(n);
      }
      e.end_u32_length(m);
      e.end_record(r);
    });
    group(Op::kChunkIndex, [&] {
      for (const ChunkIndexEntry& c : chunk_index) {
        const std::size_t r = e.begin_record(Op::kChunkIndex);
        e.u64(c.start_ns);
        e.u64(c.end_ns);
        e.u64(c.offset);
        e.u64(c.length);
        const std::size_t m = e.begin_u32_length();
        for (const auto& [ch, o] : c.index_offsets) {
          e.u16(ch);
          e.u64(o);
        }
        e.end_u32_length(m);
        e.u64(c.index_length);
        e.str(detail::chunk_compression_name(options.compression));
        e.u64(c.compressed);
        e.u64(c.uncompressed);
        e.end_record(r);
      }
    });
    group(Op::kMetadataIndex, [&] {
      for (const MetadataIndexEntry& m : metadata_index) {
        const std::size_t r = e.begin_record(Op::kMetadataIndex);
        e.u64(m.offset);
        e.u64(m.length);
        e.str(m.name);
        e.end_record(r);
      }
    });
    const std::uint64_t summary_offset_start = summary_start + out.size();
    for (const Group& g : groups) {
      const std::size_t r = e.begin_record(Op::kSummaryOffset);
      e.u8(static_cast<std::uint8_t>(g.op));
      e.u64(g.start);
      e.u64(g.length);
      e.end_record(r);
    }
    // The footer's CRC covers the summary section up to and including summary_offset_start.
    const std::size_t r = e.begin_record(Op::kFooter);
    e.u64(groups.empty() ? 0 : summary_start);
    e.u64(summary_offset_start);
    e.end_record(r);  // the length is fixed below: content is 20 bytes with the CRC
    const std::uint64_t footer_len = detail::kFooterContent;
    for (int i = 0; i < 8; ++i)
      out[r + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(footer_len >> (8 * i));
    e.u32(detail::crc32_of(out));
    e.bytes(detail::kMagic);
    put(out, false);
    sync();
  }

  static void encode_schema(Encoder& e, const Schema& s) {
    const std::size_t r = e.begin_record(Op::kSchema);
    e.u16(s.id);
    e.str(s.name);
    e.str(s.encoding);
    e.u32(static_cast<std::uint32_t>(s.data.size()));
    e.bytes({reinterpret_cast<const std::uint8_t*>(s.data.data()), s.data.size()});
    e.end_record(r);
  }

  static void encode_channel(Encoder& e, const Channel& c) {
    const std::size_t r = e.begin_record(Op::kChannel);
    e.u16(c.id);
    e.u16(c.schema_id);
    e.str(c.topic);
    e.str(c.message_encoding);
    e.string_map(c.metadata);
    e.end_record(r);
  }
};

Writer::Writer(const std::string& path, WriterOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->options = std::move(options);
  if (impl_->options.chunk_bytes == 0) impl_->options.chunk_bytes = 1;
  impl_->file = std::fopen(path.c_str(), "wb");
  if (impl_->file == nullptr) impl_->fail("cannot open");
  detail::Bytes out;
  out.append(detail::kMagic);
  Encoder e(out);
  const std::size_t r = e.begin_record(Op::kHeader);
  e.str(impl_->options.profile);
  e.str(impl_->options.library);
  e.end_record(r);
  try {
    impl_->put(out);
    impl_->sync();
  } catch (...) {
    std::fclose(impl_->file);
    impl_->file = nullptr;
    throw;
  }
}

Writer::~Writer() {
  try {
    close();
  } catch (...) {
    // A destructor must not throw; the caller who cares about a failed close calls close().
  }
  if (impl_ && impl_->file != nullptr) std::fclose(impl_->file);
}

std::uint16_t Writer::add_schema(std::string name, std::string encoding, std::string data) {
  if (impl_->schemas.size() >= 0xFFFE) throw std::length_error("mcap: too many schemas");
  Schema s{static_cast<std::uint16_t>(impl_->schemas.size() + 1), std::move(name),
           std::move(encoding), std::move(data)};
  // Written now, outside any chunk (the open chunk is still in memory, so this lands before
  // the chunk that holds the first message of a channel using it).
  detail::Bytes out;
  Encoder e(out);
  Impl::encode_schema(e, s);
  impl_->put(out);
  impl_->schemas.push_back(std::move(s));
  return impl_->schemas.back().id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, std::string topic,
                                  std::string message_encoding,
                                  std::map<std::string, std::string> metadata) {
  if (schema_id > impl_->schemas.size())
    throw std::invalid_argument("mcap: add_channel(" + topic + "): no schema " +
                                std::to_string(schema_id));
  if (impl_->channels.size() >= 0xFFFE) throw std::length_error("mcap: too many channels");
  Channel c{static_cast<std::uint16_t>(impl_->channels.size() + 1), schema_id, std::move(topic),
            std::move(message_encoding), std::move(metadata)};
  detail::Bytes out;
  Encoder e(out);
  Impl::encode_channel(e, c);
  impl_->put(out);
  impl_->channels.push_back(std::move(c));
  return impl_->channels.back().id;
}

void Writer::write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                   std::uint64_t publish_time_ns, std::span<const std::uint8_t> data) {
  Impl& m = *impl_;
  if (channel_id == 0 || channel_id > m.channels.size())
    throw std::invalid_argument("mcap: write to unknown channel " + std::to_string(channel_id));
  m.check_writable();
  if (!m.chunk.empty()) {
    const std::uint64_t lo = std::min(m.chunk_start_ns, log_time_ns);
    const std::uint64_t hi = std::max(m.chunk_end_ns, log_time_ns);
    if (hi - lo > m.options.chunk_span_ns) m.close_chunk();
  }
  if (m.chunk.empty()) {
    m.chunk_start_ns = m.chunk_end_ns = log_time_ns;
  } else {
    m.chunk_start_ns = std::min(m.chunk_start_ns, log_time_ns);
    m.chunk_end_ns = std::max(m.chunk_end_ns, log_time_ns);
  }
  m.chunk_entries[channel_id].emplace_back(log_time_ns, m.chunk.size());
  m.reserve_chunk(detail::kRecordHeader + 2 + 4 + 8 + 8 + data.size());
  Encoder e(m.chunk);
  const std::size_t r = e.begin_record(Op::kMessage);
  e.u16(channel_id);
  e.u32(sequence);
  e.u64(log_time_ns);
  e.u64(publish_time_ns);
  e.bytes(data);
  e.end_record(r);
  if (m.messages == 0) {
    m.start_ns = m.end_ns = log_time_ns;
  } else {
    m.start_ns = std::min(m.start_ns, log_time_ns);
    m.end_ns = std::max(m.end_ns, log_time_ns);
  }
  ++m.messages;
  ++m.channel_counts[channel_id];
  if (m.chunk.size() >= m.options.chunk_bytes) m.close_chunk();
}

void Writer::add_metadata(std::string name, std::map<std::string, std::string> entries) {
  detail::Bytes out;
  Encoder e(out);
  const std::size_t r = e.begin_record(Op::kMetadata);
  e.str(name);
  e.string_map(entries);
  e.end_record(r);
  impl_->metadata_index.push_back({impl_->offset, out.size(), std::move(name)});
  impl_->put(out);
}

void Writer::flush() {
  if (impl_->file == nullptr) return;
  impl_->check_writable();
  impl_->close_chunk();
  impl_->sync();
}

void Writer::close() {
  Impl& m = *impl_;
  if (m.closed || m.file == nullptr) return;
  m.closed = true;  // a close that fails half-way is not retried: the file is what it is
  if (!m.failure.empty()) {
    // Writing failed: the file ends with the last complete chunk, and stays that way.
    std::FILE* f = m.file;
    m.file = nullptr;
    std::fclose(f);
    return;
  }
  m.close_chunk();
  m.write_summary();
  std::FILE* f = m.file;
  m.file = nullptr;
  if (std::fclose(f) != 0) m.fail("cannot close");
}

std::uint64_t Writer::messages() const {
  return impl_->messages;
}
std::uint64_t Writer::bytes_on_disk() const {
  return impl_->offset;
}
std::uint64_t Writer::messages_on_disk() const {
  return impl_->flushed_messages;
}
const std::string& Writer::failure() const {
  return impl_->failure;
}

}  // namespace bcnav::mcap
