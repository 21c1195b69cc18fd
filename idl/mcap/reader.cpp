// The MCAP reader. The data section is scanned linearly, record by record, which is also how
// a recording without summary or footer (a killed recorder) is read. The summary, when there
// is one, is only used to cross-check what the scan found and to find the next chunk after a
// record whose length cannot be trusted; nothing read depends on it.
//
// Damage never throws: each problem becomes a Damage{offset, what} and the scan resumes at the
// next record it can trust. A chunk is validated whole (decompression, size, CRC, every record
// inside) before any of its messages is delivered, so a damaged chunk delivers nothing.
#include <algorithm>
#include <set>

#include "idl/mcap/compression.hpp"
#include "idl/mcap/mcap.hpp"
#include "idl/mcap/records.hpp"
#include "idl/mcap/source.hpp"

namespace bcnav::mcap {

using detail::Decoder;
using detail::Op;

namespace {

// No bcnav chunk comes near this (the recorder closes chunks at 1 MiB); it bounds what a
// chunk header can make the reader allocate.
constexpr std::uint64_t kMaxChunkBytes = 256ull << 20;

std::string op_label(std::uint8_t op) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02x", op);
  return std::string(detail::op_name(op)) + " record (opcode " + buf + ")";
}

struct ChunkIndexEntry {
  std::uint64_t offset = 0, length = 0;
};

// What the summary section says, for the cross-checks.
struct SummaryInfo {
  bool footer = false;   // a well-formed footer and closing magic
  bool present = false;  // summary section present and readable
  bool crc_ok = true;
  std::uint64_t start = 0;  // summary start offset
  std::optional<std::uint64_t> statistics_at;
  std::uint64_t message_count = 0;
  std::uint32_t chunk_count = 0;
  std::map<std::uint16_t, std::uint64_t> channel_counts;
  std::vector<ChunkIndexEntry> chunks;  // sorted by offset
  std::vector<Schema> schemas;
  std::vector<Channel> channels;
};

struct Parsed {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0, publish_time = 0;
  std::span<const std::uint8_t> data;
};

bool parse_schema(Decoder& d, Schema& s) {
  s.id = d.u16();
  s.name = d.str();
  s.encoding = d.str();
  const auto data = d.bytes(d.u32());
  s.data.assign(reinterpret_cast<const char*>(data.data()), data.size());
  return d.ok();
}

bool parse_channel(Decoder& d, Channel& c) {
  c.id = d.u16();
  c.schema_id = d.u16();
  c.topic = d.str();
  c.message_encoding = d.str();
  c.metadata = d.string_map();
  return d.ok();
}

bool parse_message(Decoder& d, Parsed& m) {
  m.channel_id = d.u16();
  m.sequence = d.u32();
  m.log_time = d.u64();
  m.publish_time = d.u64();
  m.data = d.rest();
  return d.ok();
}

bool same(const Schema& a, const Schema& b) {
  return a.name == b.name && a.encoding == b.encoding && a.data == b.data;
}
bool same(const Channel& a, const Channel& b) {
  return a.schema_id == b.schema_id && a.topic == b.topic &&
         a.message_encoding == b.message_encoding && a.metadata == b.metadata;
}

}  // namespace

struct Reader::Impl {
  std::unique_ptr<detail::Source> src;
  std::vector<Schema> schemas;
  std::vector<Channel> channels;
  std::vector<Damage> damage;
  std::vector<Metadata> metadata;
  std::string profile, library;
  std::uint64_t chunks = 0;
  std::map<std::string, std::uint64_t> chunks_by_compression;
  std::uint64_t chunk_bytes_compressed = 0;
  std::uint64_t chunk_bytes_uncompressed = 0;
  std::string last_chunk_compression;  // of the chunk read_chunk() accepted last
  std::uint64_t last_chunk_packed = 0;
  std::uint64_t messages = 0;
  bool stopped = false;
  SummaryInfo summary;

  // Reused record after record, chunk after chunk: each keeps the capacity of the largest
  // record (chunk) read so far.
  detail::Bytes record;  // content of the record being read
  detail::Bytes chunk;   // decompressed records of the chunk being read (compressed chunks)
  detail::Decompressor decompressor;
  // A CRC read_chunk() computed over part of `record`: the stored data of an uncompressed
  // chunk, whose chunk CRC and data section CRC cover the same bytes.
  struct PartCrc {
    std::size_t at = 0, length = 0;
    std::uint32_t crc = 0;
  };

  void add_damage(std::uint64_t at, std::string what) { damage.push_back({at, std::move(what)}); }

  // Index by id into schemas/channels: a file may define thousands, each message looks one up.
  std::map<std::uint16_t, std::size_t> schema_at, channel_at;

  const Schema* find_schema(std::uint16_t id) const {
    const auto it = schema_at.find(id);
    return it == schema_at.end() ? nullptr : &schemas[it->second];
  }
  const Channel* find_channel(std::uint16_t id) const {
    const auto it = channel_at.find(id);
    return it == channel_at.end() ? nullptr : &channels[it->second];
  }

  // Adds a schema or channel; a redefinition with other content is damage (the first wins).
  void add_schema(std::uint64_t at, Schema s) {
    if (s.id == 0) return add_damage(at, "Schema record with id 0 (reserved for no schema)");
    if (const Schema* old = find_schema(s.id)) {
      if (!same(*old, s))
        add_damage(at, "schema " + std::to_string(s.id) + " redefined with other content");
      return;
    }
    schema_at[s.id] = schemas.size();
    schemas.push_back(std::move(s));
  }
  void add_channel(std::uint64_t at, Channel c) {
    if (const Channel* old = find_channel(c.id)) {
      if (!same(*old, c))
        add_damage(at, "channel " + std::to_string(c.id) + " redefined with other content");
      return;
    }
    if (c.schema_id != 0 && find_schema(c.schema_id) == nullptr) {
      add_damage(at, "channel " + std::to_string(c.id) + " (" + c.topic + ") names schema " +
                         std::to_string(c.schema_id) + ", which is not defined before it");
    }
    channel_at[c.id] = channels.size();
    channels.push_back(std::move(c));
  }

  // ---- summary (for cross-checks and re-synchronisation only) ----
  void read_summary() {
    summary = SummaryInfo{};
    const std::uint64_t size = src->size();
    const std::uint64_t tail = detail::kRecordHeader + detail::kFooterContent + 8;
    if (size < 8 + tail) return;
    detail::Bytes b;
    if (!src->read(size - tail, tail, b)) return;
    if (!std::equal(detail::kMagic.begin(), detail::kMagic.end(), b.end() - 8)) return;
    Decoder d(b);
    const std::uint8_t op = d.u8();
    const std::uint64_t len = d.u64();
    const std::uint64_t start = d.u64();
    const std::uint64_t offsets_start = d.u64();
    const std::uint32_t crc = d.u32();
    const std::uint64_t footer_at = size - tail;
    if (op != static_cast<std::uint8_t>(Op::kFooter) || len != detail::kFooterContent) return;
    summary.footer = true;
    if (start == 0) return;  // a footer without summary: allowed, nothing to check against
    if (start < 8 || start > footer_at ||
        (offsets_start != 0 && (offsets_start < start || offsets_start > footer_at))) {
      add_damage(footer_at, "footer: summary offsets " + std::to_string(start) + "/" +
                                std::to_string(offsets_start) + " outside the file");
      return;
    }
    detail::Bytes bytes;
    // The summary CRC covers the summary up to the footer's summary_offset_start field.
    if (!src->read(start, footer_at + detail::kRecordHeader + 16 - start, bytes)) return;
    if (crc != 0) {
      const std::uint32_t got = detail::crc32_of(bytes);
      if (got != crc) {
        summary.crc_ok = false;
        add_damage(start, "summary CRC mismatch: stored " + detail::hex32(crc) + ", computed " +
                              detail::hex32(got) + "; summary ignored");
        return;
      }
    }
    summary.present = true;
    summary.start = start;
    const std::uint64_t end = (offsets_start != 0 ? offsets_start : footer_at) - start;
    std::uint64_t pos = 0;
    while (pos < end) {
      if (end - pos < detail::kRecordHeader) break;
      Decoder h(std::span<const std::uint8_t>(bytes).subspan(pos, detail::kRecordHeader));
      const std::uint8_t rop = h.u8();
      const std::uint64_t rlen = h.u64();
      if (rlen > end - pos - detail::kRecordHeader) {
        add_damage(start + pos, "summary: " + op_label(rop) + " runs past the summary section");
        summary.present = false;
        return;
      }
      Decoder r(std::span<const std::uint8_t>(bytes).subspan(pos + detail::kRecordHeader, rlen));
      bool ok = true;
      switch (static_cast<Op>(rop)) {
        case Op::kSchema: {
          Schema s;
          ok = parse_schema(r, s);
          if (ok) summary.schemas.push_back(std::move(s));
          break;
        }
        case Op::kChannel: {
          Channel c;
          ok = parse_channel(r, c);
          if (ok) summary.channels.push_back(std::move(c));
          break;
        }
        case Op::kStatistics: {
          summary.statistics_at = start + pos;
          summary.message_count = r.u64();
          r.u16();  // schemas
          r.u32();  // channels
          r.u32();  // attachments
          r.u32();  // metadata
          summary.chunk_count = r.u32();
          r.u64();
          r.u64();
          Decoder m(r.bytes(r.u32()));
          while (r.ok() && m.ok() && !m.at_end()) {
            const std::uint16_t ch = m.u16();
            const std::uint64_t n = m.u64();
            if (m.ok()) summary.channel_counts[ch] = n;
          }
          ok = r.ok() && m.ok();
          break;
        }
        case Op::kChunkIndex: {
          r.u64();
          r.u64();
          ChunkIndexEntry c;
          c.offset = r.u64();
          c.length = r.u64();
          ok = r.ok();
          if (ok) summary.chunks.push_back(c);
          break;
        }
        default:
          break;  // other summary records are not needed for the checks
      }
      if (!ok) add_damage(start + pos, "summary: malformed " + op_label(rop));
      pos += detail::kRecordHeader + rlen;
    }
    std::sort(summary.chunks.begin(), summary.chunks.end(),
              [](const auto& x, const auto& y) { return x.offset < y.offset; });
  }

  // After a record whose length runs past the end: the next indexed chunk after `pos` whose
  // header agrees with its index entry, if the summary knows one.
  std::optional<std::uint64_t> next_indexed_chunk(std::uint64_t pos) {
    for (const ChunkIndexEntry& c : summary.chunks) {
      if (c.offset <= pos) continue;
      detail::Bytes h;
      if (!src->read(c.offset, detail::kRecordHeader, h)) return std::nullopt;
      Decoder d(h);
      if (d.u8() == static_cast<std::uint8_t>(Op::kChunk) &&
          d.u64() + detail::kRecordHeader == c.length)
        return c.offset;
    }
    return std::nullopt;
  }

  // ---- chunks ----
  // Validates a chunk and everything in it; on success appends its schemas, channels and
  // messages (spans into `chunk`, or into `record` for an uncompressed chunk, which is read
  // where it lies) and sets `data` to the chunk's records. Returns false after recording the
  // damage. `part` is set when the chunk CRC was computed over bytes of the record.
  bool read_chunk(std::uint64_t at, std::vector<Parsed>& out,
                  std::map<std::uint16_t, std::uint64_t>& per_channel,
                  std::span<const std::uint8_t>& data, std::optional<PartCrc>& part) {
    Decoder d(record);
    const std::uint64_t start_ns = d.u64();
    const std::uint64_t end_ns = d.u64();
    const std::uint64_t usize = d.u64();
    const std::uint32_t ucrc = d.u32();
    const std::string compression = d.str();
    const auto packed = d.bytes(d.u64());
    if (!d.ok()) {
      add_damage(at, "chunk: header fields run past the record's length");
      return false;
    }
    std::optional<Compression> c =
        compression.empty() ? std::optional(Compression::kNone) : parse_compression(compression);
    if (!c || compression == "none") {
      add_damage(at,
                 "chunk: unknown compression \"" + compression.substr(0, 32) + "\"; chunk skipped");
      return false;
    }
    if (usize > kMaxChunkBytes) {
      add_damage(at, "chunk: uncompressed size " + std::to_string(usize) + " exceeds the " +
                         std::to_string(kMaxChunkBytes) + "-byte limit; chunk skipped");
      return false;
    }
    if (*c == Compression::kNone) {
      // The same checks and messages as for decompressed data, without the copy.
      if (packed.size() > usize) {
        add_damage(at, "chunk: chunk longer than " + std::to_string(usize) + " bytes");
        return false;
      }
      data = packed;
    } else {
      std::string error;
      if (!decompressor.decompress(*c, packed, usize, chunk, error)) {
        add_damage(at, "chunk: " + error);
        return false;
      }
      data = chunk;
    }
    if (data.size() != usize) {
      add_damage(at, "chunk: decompressed to " + std::to_string(data.size()) +
                         " bytes, header says " + std::to_string(usize));
      return false;
    }
    if (ucrc != 0) {
      const std::uint32_t got = detail::crc32_of(data);
      if (*c == Compression::kNone)
        part = PartCrc{static_cast<std::size_t>(packed.data() - record.data()), packed.size(), got};
      if (got != ucrc) {
        add_damage(at, "chunk CRC mismatch: stored " + detail::hex32(ucrc) + ", computed " +
                           detail::hex32(got));
        return false;
      }
    }
    last_chunk_compression = std::string(name_of(*c));
    last_chunk_packed = packed.size();
    std::vector<Schema> new_schemas;
    std::vector<Channel> new_channels;
    std::set<std::uint16_t> new_channel_ids;
    auto known_channel = [&](std::uint16_t id) {
      return find_channel(id) != nullptr || new_channel_ids.count(id) != 0;
    };
    std::uint64_t pos = 0;
    while (pos < data.size()) {
      auto fail = [&](const std::string& what) {
        add_damage(at, "chunk: record at +" + std::to_string(pos) + " of its data: " + what);
        return false;
      };
      if (data.size() - pos < detail::kRecordHeader) return fail("truncated record header");
      Decoder h(data.subspan(pos, detail::kRecordHeader));
      const std::uint8_t op = h.u8();
      const std::uint64_t len = h.u64();
      if (len > data.size() - pos - detail::kRecordHeader)
        return fail(op_label(op) + " runs past the chunk's end");
      Decoder r(data.subspan(pos + detail::kRecordHeader, len));
      switch (static_cast<Op>(op)) {
        case Op::kSchema: {
          Schema s;
          if (!parse_schema(r, s)) return fail("malformed Schema");
          new_schemas.push_back(std::move(s));
          break;
        }
        case Op::kChannel: {
          Channel ch;
          if (!parse_channel(r, ch)) return fail("malformed Channel");
          new_channel_ids.insert(ch.id);
          new_channels.push_back(std::move(ch));
          break;
        }
        case Op::kMessage: {
          Parsed m;
          if (!parse_message(r, m)) return fail("malformed Message");
          if (!known_channel(m.channel_id))
            return fail("message on channel " + std::to_string(m.channel_id) +
                        ", which is not defined before it");
          if (m.log_time < start_ns || m.log_time > end_ns)
            return fail("message log time " + std::to_string(m.log_time) +
                        " outside the chunk's range [" + std::to_string(start_ns) + ", " +
                        std::to_string(end_ns) + "]");
          ++per_channel[m.channel_id];
          out.push_back(m);
          break;
        }
        default:
          if (op >= static_cast<std::uint8_t>(Op::kHeader) &&
              op <= static_cast<std::uint8_t>(Op::kDataEnd))
            return fail(op_label(op) + " is not allowed inside a chunk");
          break;  // unknown opcodes are skipped (spec)
      }
      pos += detail::kRecordHeader + len;
    }
    for (Schema& s : new_schemas) add_schema(at, std::move(s));
    for (Channel& ch : new_channels) add_channel(at, std::move(ch));
    return true;
  }

  // ---- the scan ----
  void scan(const std::function<bool(const MessageView&)>& on_message) {
    schemas.clear();
    channels.clear();
    schema_at.clear();
    channel_at.clear();
    damage.clear();
    metadata.clear();
    profile.clear();
    library.clear();
    chunks = messages = 0;
    chunks_by_compression.clear();
    chunk_bytes_compressed = chunk_bytes_uncompressed = 0;
    stopped = false;
    read_summary();

    const std::uint64_t size = src->size();
    std::uint64_t pos = detail::kMagic.size();
    std::uint32_t crc = detail::crc32_of(detail::kMagic);
    bool crc_valid = true;  // false once a resync skipped bytes
    bool closed = false;    // DataEnd (or a footer) reached
    detail::Bytes head;
    // The last good chunk's messages per channel, to check the MessageIndex records after it.
    std::optional<std::map<std::uint16_t, std::uint64_t>> last_chunk;
    std::vector<Parsed> parsed;

    auto deliver = [&](const Parsed& p) {
      ++messages;
      if (!on_message) return true;
      MessageView v{p.channel_id, p.sequence, p.log_time, p.publish_time, p.data};
      return on_message(v);
    };

    while (!stopped) {
      if (pos == size) {
        add_damage(pos,
                   "file ends without DataEnd or footer: the recording was not closed "
                   "(killed writer?)");
        break;
      }
      if (size - pos < detail::kRecordHeader) {
        add_damage(pos, "truncated record: " + std::to_string(size - pos) +
                            " bytes left, a record header takes 9");
        break;
      }
      src->read(pos, detail::kRecordHeader, head);
      Decoder h(head);
      const std::uint8_t op = h.u8();
      const std::uint64_t len = h.u64();
      if (len > size - pos - detail::kRecordHeader) {
        std::string what = op_label(op) + ": length " + std::to_string(len) +
                           " runs past the end of the file (" +
                           std::to_string(size - pos - detail::kRecordHeader) + " bytes left)";
        if (auto next = next_indexed_chunk(pos)) {
          add_damage(pos,
                     what + "; resuming at the next indexed chunk at " + std::to_string(*next));
          pos = *next;
          crc_valid = false;
          last_chunk.reset();
          continue;
        }
        add_damage(pos, what);
        break;
      }
      if (!src->read(pos + detail::kRecordHeader, len, record)) {
        add_damage(pos, op_label(op) + ": cannot read " + std::to_string(len) + " bytes");
        break;
      }
      if (static_cast<Op>(op) == Op::kDataEnd) {
        Decoder r(record);
        const std::uint32_t stored = r.u32();
        if (!r.ok()) {
          add_damage(pos, "malformed DataEnd record");
        } else if (stored != 0 && crc_valid && stored != crc) {
          add_damage(pos, "data section CRC mismatch: stored " + detail::hex32(stored) +
                              ", computed " + detail::hex32(crc));
        }
        closed = true;
        break;
      }
      crc = detail::crc32_update(crc, head);
      if (static_cast<Op>(op) != Op::kChunk) crc = detail::crc32_update(crc, record);
      Decoder r(record);
      switch (static_cast<Op>(op)) {
        case Op::kHeader:
          profile = r.str();
          library = r.str();
          if (!r.ok()) add_damage(pos, "malformed Header record");
          if (pos != detail::kMagic.size()) add_damage(pos, "Header record not at the start");
          break;
        case Op::kFooter:
          add_damage(pos, "Footer without DataEnd before it");
          closed = true;
          stopped = true;
          break;
        case Op::kSchema: {
          Schema s;
          if (parse_schema(r, s))
            add_schema(pos, std::move(s));
          else
            add_damage(pos, "malformed Schema record");
          break;
        }
        case Op::kChannel: {
          Channel c;
          if (parse_channel(r, c))
            add_channel(pos, std::move(c));
          else
            add_damage(pos, "malformed Channel record");
          break;
        }
        case Op::kMessage: {
          Parsed m;
          if (!parse_message(r, m)) {
            add_damage(pos, "malformed Message record");
          } else if (find_channel(m.channel_id) == nullptr) {
            add_damage(pos, "message on channel " + std::to_string(m.channel_id) +
                                ", which is not defined before it; not delivered");
          } else if (!deliver(m)) {
            stopped = true;
          }
          break;
        }
        case Op::kChunk: {
          parsed.clear();
          std::map<std::uint16_t, std::uint64_t> per_channel;
          std::span<const std::uint8_t> data;
          std::optional<PartCrc> part;
          const bool good = read_chunk(pos, parsed, per_channel, data, part);
          crc = data_crc(crc, part);
          if (good) {
            ++chunks;
            ++chunks_by_compression[last_chunk_compression];
            chunk_bytes_compressed += last_chunk_packed;
            chunk_bytes_uncompressed += data.size();
            last_chunk = std::move(per_channel);
            for (const Parsed& p : parsed)
              if (!deliver(p)) {
                stopped = true;
                break;
              }
          } else {
            last_chunk.reset();
          }
          break;
        }
        case Op::kMessageIndex: {
          const std::uint16_t ch = r.u16();
          const std::uint32_t n = r.u32();
          if (!r.ok() || n % 16 != 0 || n != r.remaining()) {
            add_damage(pos, "malformed MessageIndex record");
          } else if (last_chunk) {
            const auto it = last_chunk->find(ch);
            const std::uint64_t have = it == last_chunk->end() ? 0 : it->second;
            if (have != n / 16)
              add_damage(pos, "MessageIndex of channel " + std::to_string(ch) + " lists " +
                                  std::to_string(n / 16) + " messages, its chunk holds " +
                                  std::to_string(have));
          }
          break;
        }
        case Op::kMetadata: {
          Metadata md;
          md.name = r.str();
          md.entries = r.string_map();
          if (r.ok())
            metadata.push_back(std::move(md));
          else
            add_damage(pos, "malformed Metadata record");
          break;
        }
        default:
          break;  // attachments, summary-type records and unknown opcodes
      }
      pos += detail::kRecordHeader + len;
    }
    if (!stopped && closed) {
      if (!summary.footer)
        add_damage(size, "no footer at the end of the file: truncated after the data section");
      cross_check();
    }
  }

  // The data section CRC `crc` extended over `record`, taking the CRC of `part` of it as
  // given rather than computing it again.
  std::uint32_t data_crc(std::uint32_t crc, const std::optional<PartCrc>& part) const {
    const std::span<const std::uint8_t> all(record);
    if (!part) return detail::crc32_update(crc, all);
    crc = detail::crc32_update(crc, all.first(part->at));
    crc = detail::crc32_append(crc, part->crc, part->length);
    return detail::crc32_update(crc, all.subspan(part->at + part->length));
  }

  // What the summary says against what the scan found. Mismatches are damage; the data read
  // stays as read.
  bool cross_check() {
    if (!summary.present) return false;
    const std::size_t before = damage.size();
    const std::uint64_t at = summary.statistics_at.value_or(summary.start);
    if (summary.statistics_at) {
      if (summary.message_count != messages)
        add_damage(at, "statistics say " + std::to_string(summary.message_count) + " messages, " +
                           std::to_string(messages) + " were read");
      if (summary.chunk_count != chunks)
        add_damage(at, "statistics say " + std::to_string(summary.chunk_count) + " chunks, " +
                           std::to_string(chunks) + " were read");
    }
    if (!summary.chunks.empty() && summary.chunks.size() != summary.chunk_count &&
        summary.statistics_at)
      add_damage(at, "summary has " + std::to_string(summary.chunks.size()) +
                         " chunk indexes, statistics say " + std::to_string(summary.chunk_count) +
                         " chunks");
    for (const Schema& s : summary.schemas) {
      const Schema* mine = find_schema(s.id);
      if (mine == nullptr || !same(*mine, s))
        add_damage(summary.start, "summary schema " + std::to_string(s.id) + " (" +
                                      s.name.substr(0, 64) + ") differs from the data section's");
    }
    for (const Channel& c : summary.channels) {
      const Channel* mine = find_channel(c.id);
      if (mine == nullptr || !same(*mine, c))
        add_damage(summary.start, "summary channel " + std::to_string(c.id) + " (" +
                                      c.topic.substr(0, 64) + ") differs from the data section's");
    }
    return damage.size() == before;
  }
};

Reader::Reader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->src = detail::open_file(path);
}
Reader::Reader(std::vector<std::uint8_t> bytes) : impl_(std::make_unique<Impl>()) {
  impl_->src = detail::from_bytes(std::move(bytes));
}
Reader::~Reader() = default;
Reader::Reader(Reader&&) noexcept = default;
Reader& Reader::operator=(Reader&&) noexcept = default;

void Reader::read(const std::function<bool(const MessageView&)>& on_message) {
  impl_->scan(on_message);
}

const std::vector<Schema>& Reader::schemas() const {
  return impl_->schemas;
}
const std::vector<Channel>& Reader::channels() const {
  return impl_->channels;
}
const Channel* Reader::channel(std::uint16_t id) const {
  return impl_->find_channel(id);
}
const Schema* Reader::schema(std::uint16_t id) const {
  return impl_->find_schema(id);
}
const std::vector<Damage>& Reader::damage() const {
  return impl_->damage;
}
const std::vector<Metadata>& Reader::metadata() const {
  return impl_->metadata;
}

Summary Reader::summarize() {
  std::map<std::uint16_t, ChannelSummary> per;
  Summary s;
  bool any = false;
  impl_->scan([&](const MessageView& m) {
    ChannelSummary& c = per[m.channel_id];
    if (c.messages == 0) {
      c.first_log_time_ns = c.last_log_time_ns = m.log_time_ns;
    } else {
      c.first_log_time_ns = std::min(c.first_log_time_ns, m.log_time_ns);
      c.last_log_time_ns = std::max(c.last_log_time_ns, m.log_time_ns);
    }
    ++c.messages;
    c.bytes += m.data.size();
    if (!any) {
      s.start_ns = s.end_ns = m.log_time_ns;
      any = true;
    }
    s.start_ns = std::min(s.start_ns, m.log_time_ns);
    s.end_ns = std::max(s.end_ns, m.log_time_ns);
    return true;
  });
  Impl& m = *impl_;
  s.profile = m.profile;
  s.library = m.library;
  s.schemas = m.schemas;
  std::vector<Channel> sorted = m.channels;
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  for (Channel& c : sorted) {
    ChannelSummary cs = per[c.id];
    cs.channel = std::move(c);
    s.channels.push_back(std::move(cs));
  }
  s.messages = m.messages;
  s.chunks = m.chunks;
  s.chunks_by_compression = m.chunks_by_compression;
  s.chunk_bytes_compressed = m.chunk_bytes_compressed;
  s.chunk_bytes_uncompressed = m.chunk_bytes_uncompressed;
  s.damage = m.damage;
  // Finished: the writer closed the file (footer and summary) and the summary agrees with
  // everything read - no damage anywhere.
  s.finished = m.summary.footer && m.summary.present && s.damage.empty();
  return s;
}

}  // namespace bcnav::mcap
