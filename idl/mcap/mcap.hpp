// MCAP (https://mcap.dev) recordings of the bcnav wire: one writer and one reader, written for
// this project from the format specification. A recording holds each topic as a channel whose
// schema is the type's OMG IDL text (schema encoding "omgidl") and whose messages are the CDR
// bytes exactly as they travelled (message encoding "cdr").
//
// The writer appends chunks (zstd, lz4 or uncompressed) with message indexes, then a summary
// section, summary offsets and the footer on close. Schemas and channels are written to the data
// section before their first message, outside chunks, and every finished chunk is flushed to
// the file, so a writer killed mid-run leaves a file whose complete chunks can be read back.
//
// The reader never trusts the file: every length is bounds-checked, every CRC verified. Damage
// is reported (offset and what was wrong) and everything readable around it is still delivered.
//
// Details a consumer may rely on:
// - Writer ids: schemas and channels are numbered from 1 in the order they are added.
// - The DataEnd CRC is computed, over every byte before the DataEnd record, leading magic
//   included; chunk uncompressed_crc and the footer's summary CRC are always filled.
// - The reader delivers the messages of a chunk only after the whole chunk checked out
//   (decompression, size, CRC, every record in it); a damaged chunk delivers none. A message
//   on a channel not defined before it is reported as damage and not delivered.
// - Unknown schema or message encodings are not damage: the consumer decides what to do.
// - A file is read on demand, not loaded whole; allocations are bounded by the file size and,
//   for a chunk's decompressed data, by its declared size and at most 256 MiB.
// - A Writer or Reader keeps its chunk buffers and compression contexts from chunk to chunk,
//   for its lifetime: it holds about its largest chunk, uncompressed and compressed, however
//   long the recording.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace bcnav::mcap {

// A file that cannot be read or written at all: missing, empty, not MCAP, unwritable.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Compression : std::uint8_t { kNone, kZstd, kLz4 };
std::string_view name_of(Compression c);                           // "none", "zstd", "lz4"
std::optional<Compression> parse_compression(std::string_view s);  // the same names

struct Schema {
  std::uint16_t id = 0;
  std::string name;      // e.g. "bcnav::msg::LaserScan"
  std::string encoding;  // "omgidl"
  std::string data;      // the IDL text
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;  // 0: no schema
  std::string topic;
  std::string message_encoding;  // "cdr"
  std::map<std::string, std::string> metadata;
};

struct Metadata {
  std::string name;
  std::map<std::string, std::string> entries;
};

struct MessageView {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0;       // when the recorder received it
  std::uint64_t publish_time_ns = 0;   // the writer's source timestamp
  std::span<const std::uint8_t> data;  // valid only during the callback
};

struct WriterOptions {
  Compression compression = Compression::kZstd;
  std::uint64_t chunk_bytes = 1u << 20;         // uncompressed bytes that close a chunk
  std::uint64_t chunk_span_ns = 1'000'000'000;  // log-time span that closes a chunk: bounds
                                                // what a killed recorder loses
  std::string profile;                          // header profile ("" = none)
  std::string library = "bcnav";
};

// Single-threaded: the owner serialises calls.
class Writer {
 public:
  Writer(const std::string& path, WriterOptions options);  // throws Error naming the path
  ~Writer();                                               // closes; never throws
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  std::uint16_t add_schema(std::string name, std::string encoding, std::string data);
  std::uint16_t add_channel(std::uint16_t schema_id, std::string topic,
                            std::string message_encoding,
                            std::map<std::string, std::string> metadata = {});
  void write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
             std::uint64_t publish_time_ns, std::span<const std::uint8_t> data);
  void add_metadata(std::string name, std::map<std::string, std::string> entries);
  void flush();  // finishes the open chunk and flushes it to the file
  void close();  // last chunk, data end, summary, summary offsets, footer; idempotent

  std::uint64_t messages() const;
  std::uint64_t bytes_on_disk() const;
  // Messages in the file for certain: those of the chunks flushed whole.
  std::uint64_t messages_on_disk() const;
  // Why writing stopped, empty while it works. A write that fails (disk full, short write)
  // throws Error naming the file and the reason, cuts the file back to the last record flushed
  // whole and stops the writer: every later write throws the same, and close() leaves the file
  // as it is then (no summary, no footer: it reads like a recording whose writer was killed).
  const std::string& failure() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct Damage {
  std::uint64_t offset = 0;  // byte offset in the file
  std::string what;          // e.g. "chunk CRC mismatch: stored 0x…, computed 0x…"
};

struct ChannelSummary {
  Channel channel;
  std::uint64_t messages = 0;
  std::uint64_t bytes = 0;
  std::uint64_t first_log_time_ns = 0;
  std::uint64_t last_log_time_ns = 0;
};

struct Summary {
  std::string profile;
  std::string library;
  std::vector<Schema> schemas;
  std::vector<ChannelSummary> channels;  // by channel id
  std::uint64_t messages = 0;
  std::uint64_t chunks = 0;                                    // read whole and valid
  std::map<std::string, std::uint64_t> chunks_by_compression;  // "zstd", "lz4", "none"
  std::uint64_t chunk_bytes_compressed = 0;                    // as stored
  std::uint64_t chunk_bytes_uncompressed = 0;                  // after decompression
  std::uint64_t start_ns = 0;
  std::uint64_t end_ns = 0;
  bool finished = false;  // footer and summary section present and consistent
  std::vector<Damage> damage;
};

class Reader {
 public:
  explicit Reader(const std::string& path);          // throws Error (missing, empty, not MCAP)
  explicit Reader(std::vector<std::uint8_t> bytes);  // the same checks, for tests and fuzzing
  ~Reader();
  Reader(Reader&&) noexcept;
  Reader& operator=(Reader&&) noexcept;

  // Every readable message in file order (log-time order for a bcnav recording). Schemas and
  // channels are known before their first message is delivered. Return false to stop early.
  // Damage does not throw: it is recorded and reading resumes at the next readable chunk.
  void read(const std::function<bool(const MessageView&)>& on_message);

  const std::vector<Schema>& schemas() const;    // known so far (all, after read())
  const std::vector<Channel>& channels() const;  // known so far (all, after read())
  const Channel* channel(std::uint16_t id) const;
  const Schema* schema(std::uint16_t id) const;
  const std::vector<Damage>& damage() const;
  const std::vector<Metadata>& metadata() const;  // Metadata records of the data section

  // Reads the whole file and tells what is in it: what `bcnav-replay info` prints.
  Summary summarize();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bcnav::mcap
