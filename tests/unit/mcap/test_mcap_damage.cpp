// The reader on damaged recordings: a killed writer (no summary, cut after or inside a chunk),
// a flipped byte in a chunk, a length field past the end, unknown compression, truncation,
// and files that are not recordings at all. Every readable message is still delivered, and
// every problem is reported with its offset.
#include <gtest/gtest.h>
#include <zlib.h>

#include "tests/unit/mcap/mcap_test_util.hpp"

namespace bcnav::mcap {
namespace {

struct Result {
  std::vector<std::uint32_t> seqs_on_a;  // sequences of channel 1
  std::uint64_t messages = 0;
  std::vector<Damage> damage;
};

Result read_all(std::vector<std::uint8_t> bytes) {
  Reader r(std::move(bytes));
  Result out;
  r.read([&](const MessageView& m) {
    ++out.messages;
    if (m.channel_id == 1) out.seqs_on_a.push_back(m.sequence);
    return true;
  });
  out.damage = r.damage();
  return out;
}

std::string dump(const std::vector<Damage>& d) {
  std::string s;
  for (const Damage& x : d) s += std::to_string(x.offset) + ": " + x.what + "\n";
  return s;
}

bool has(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

class McapDamaged : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = test::temp_path("damaged_" +
                            std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    test::write_reference(path_, Compression::kNone);
    bytes_ = test::slurp(path_);
    chunks_ = test::chunks_of(bytes_);
    ASSERT_GE(chunks_.size(), 5u);
    std::filesystem::remove(path_);
  }
  std::uint64_t messages_before(std::size_t chunk) const {
    std::uint64_t n = 0;
    for (std::size_t i = 0; i < chunk; ++i) n += chunks_[i].messages;
    return n;
  }
  std::string path_;
  std::vector<std::uint8_t> bytes_;
  std::vector<test::ChunkInfo> chunks_;
};

TEST_F(McapDamaged, KilledWriterCutAfterAChunkRecoversEveryCompleteChunk) {
  // A killed recorder's file: everything up to the end of chunk 2 (its message indexes
  // not yet written).
  std::vector<std::uint8_t> cut(bytes_.begin(),
                                bytes_.begin() + static_cast<std::ptrdiff_t>(chunks_[2].end));
  const Result r = read_all(cut);
  EXPECT_EQ(r.messages, messages_before(3));
  ASSERT_EQ(r.damage.size(), 1u) << dump(r.damage);
  EXPECT_EQ(r.damage[0].offset, chunks_[2].end);
  EXPECT_TRUE(has(r.damage[0].what, "not closed")) << r.damage[0].what;

  Reader reader(cut);
  const Summary s = reader.summarize();
  EXPECT_FALSE(s.finished);
  EXPECT_EQ(s.messages, messages_before(3));
  EXPECT_EQ(s.chunks, 3u);
  EXPECT_EQ(s.channels.size(), 3u);  // channels are outside chunks, before them
}

TEST_F(McapDamaged, KilledWriterCutInsideAChunkRecoversTheChunksBeforeIt) {
  const std::uint64_t cut_at = (chunks_[3].offset + chunks_[3].end) / 2;
  std::vector<std::uint8_t> cut(bytes_.begin(),
                                bytes_.begin() + static_cast<std::ptrdiff_t>(cut_at));
  const Result r = read_all(cut);
  EXPECT_EQ(r.messages, messages_before(3));
  ASSERT_EQ(r.damage.size(), 1u) << dump(r.damage);
  EXPECT_EQ(r.damage[0].offset, chunks_[3].offset);
  EXPECT_TRUE(has(r.damage[0].what, "Chunk record")) << r.damage[0].what;
  EXPECT_TRUE(has(r.damage[0].what, "past the end")) << r.damage[0].what;
}

TEST_F(McapDamaged, FlippedByteInAChunkIsACrcMismatchOfThatChunkOnly) {
  // Chunk 1, well inside its records (an uncompressed chunk's header is 9 + 40 bytes).
  bytes_[chunks_[1].offset + 49 + 100] ^= 0x5A;
  const Result r = read_all(bytes_);
  EXPECT_EQ(r.messages, 120u - chunks_[1].messages);
  ASSERT_EQ(r.damage.size(), 4u) << dump(r.damage);
  EXPECT_EQ(r.damage[0].offset, chunks_[1].offset);
  EXPECT_TRUE(has(r.damage[0].what, "chunk CRC mismatch")) << r.damage[0].what;
  // The data section CRC and the summary's statistics disagree as well.
  EXPECT_TRUE(has(r.damage[1].what, "data section CRC mismatch")) << r.damage[1].what;
  EXPECT_EQ(r.damage[1].offset, test::offset_of(bytes_, 0x0F));
  const std::uint64_t stats = test::offset_of(bytes_, 0x0B);
  EXPECT_EQ(r.damage[2].offset, stats);
  EXPECT_EQ(r.damage[2].what, "statistics say 120 messages, " +
                                  std::to_string(120 - chunks_[1].messages) + " were read");
  EXPECT_EQ(r.damage[3].offset, stats);
  EXPECT_FALSE(Reader(bytes_).summarize().finished);
}

TEST_F(McapDamaged, FlippedByteInACompressedChunkLosesOnlyThatChunk) {
  const std::string p = test::temp_path("zstd_flip");
  test::write_reference(p, Compression::kZstd);
  auto b = test::slurp(p);
  std::filesystem::remove(p);
  const auto chunks = test::chunks_of(b);
  ASSERT_GE(chunks.size(), 3u);
  b[chunks[1].offset + 60 + 50] ^= 0xFF;
  const Result r = read_all(b);
  EXPECT_EQ(r.messages, 120u - chunks[1].messages);
  ASSERT_FALSE(r.damage.empty());
  EXPECT_EQ(r.damage[0].offset, chunks[1].offset);
  EXPECT_TRUE(has(r.damage[0].what, "zstd") || has(r.damage[0].what, "CRC")) << r.damage[0].what;
}

TEST_F(McapDamaged, LengthPastTheEndResumesAtTheNextIndexedChunk) {
  test::put_u64(bytes_, chunks_[2].offset + 1, 1ull << 40);
  const Result r = read_all(bytes_);
  EXPECT_EQ(r.messages, 120u - chunks_[2].messages);
  ASSERT_EQ(r.damage.size(), 3u) << dump(r.damage);
  EXPECT_EQ(r.damage[0].offset, chunks_[2].offset);
  EXPECT_TRUE(has(r.damage[0].what, "length 1099511627776 runs past the end")) << r.damage[0].what;
  EXPECT_TRUE(has(r.damage[0].what,
                  "resuming at the next indexed chunk at " + std::to_string(chunks_[3].offset)))
      << r.damage[0].what;
}

TEST_F(McapDamaged, LengthPastTheEndWithoutSummaryStopsThere) {
  std::vector<std::uint8_t> cut(bytes_.begin(),
                                bytes_.begin() + static_cast<std::ptrdiff_t>(chunks_[4].end));
  test::put_u64(cut, chunks_[2].offset + 1, ~0ull);
  const Result r = read_all(cut);
  EXPECT_EQ(r.messages, messages_before(2));
  ASSERT_EQ(r.damage.size(), 1u) << dump(r.damage);
  EXPECT_EQ(r.damage[0].offset, chunks_[2].offset);
  EXPECT_TRUE(has(r.damage[0].what, "past the end")) << r.damage[0].what;
}

TEST_F(McapDamaged, TruncatedFooterStillReadsEveryMessage) {
  std::vector<std::uint8_t> cut(bytes_.begin(), bytes_.end() - 10);
  const Result r = read_all(cut);
  EXPECT_EQ(r.messages, 120u);
  ASSERT_EQ(r.damage.size(), 1u) << dump(r.damage);
  EXPECT_EQ(r.damage[0].offset, cut.size());
  EXPECT_TRUE(has(r.damage[0].what, "no footer")) << r.damage[0].what;
}

TEST_F(McapDamaged, TruncatedRecordHeader) {
  std::vector<std::uint8_t> cut(
      bytes_.begin(), bytes_.begin() + static_cast<std::ptrdiff_t>(chunks_[1].offset + 5));
  const Result r = read_all(cut);
  EXPECT_EQ(r.messages, chunks_[0].messages);
  ASSERT_EQ(r.damage.size(), 1u) << dump(r.damage);
  EXPECT_EQ(r.damage[0].offset, chunks_[1].offset);
  EXPECT_TRUE(has(r.damage[0].what, "truncated record: 5 bytes left")) << r.damage[0].what;
}

// The reader takes an uncompressed chunk's CRC for those bytes of the data section CRC rather
// than computing it twice; without a chunk CRC it computes the data section CRC itself.
TEST_F(McapDamaged, StoredChunkWithoutCrcIsStillCoveredByTheDataSectionCrc) {
  const std::uint64_t crc_at = chunks_[1].offset + 9 + 24;       // after start, end, size
  for (std::uint64_t i = 0; i < 4; ++i) bytes_[crc_at + i] = 0;  // 0: no CRC
  const std::uint64_t data_end = test::offset_of(bytes_, 0x0F);
  const uLong crc = ::crc32(0, bytes_.data(), static_cast<uInt>(data_end));
  for (std::uint64_t i = 0; i < 4; ++i)
    bytes_[data_end + 9 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  Result r = read_all(bytes_);
  EXPECT_EQ(r.messages, 120u);
  EXPECT_TRUE(r.damage.empty()) << dump(r.damage);

  // The last byte of the chunk's data (a payload's or a publish time's): only the data
  // section CRC can tell.
  bytes_[chunks_[1].end - 1] ^= 0x5A;
  r = read_all(bytes_);
  EXPECT_EQ(r.messages, 120u);
  ASSERT_EQ(r.damage.size(), 1u) << dump(r.damage);
  EXPECT_EQ(r.damage[0].offset, data_end);
  EXPECT_TRUE(has(r.damage[0].what, "data section CRC mismatch")) << r.damage[0].what;
}

TEST_F(McapDamaged, StoppingEarlyDeliversNoMore) {
  Reader r(bytes_);
  int n = 0;
  r.read([&](const MessageView&) { return ++n < 7; });
  EXPECT_EQ(n, 7);
  EXPECT_TRUE(r.damage().empty());
}

// A hand-made recording: header, a channel, a chunk with compression "brotli", a good
// uncompressed chunk, DataEnd and a footer without summary.
struct Bytes {
  std::vector<std::uint8_t> b;
  void magic() {
    for (char c : std::string_view("\x89MCAP0\r\n")) b.push_back(static_cast<std::uint8_t>(c));
  }
  void u8(std::uint8_t v) { b.push_back(v); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    b.insert(b.end(), s.begin(), s.end());
  }
  void record(std::uint8_t op, const std::vector<std::uint8_t>& content) {
    u8(op);
    u64(content.size());
    b.insert(b.end(), content.begin(), content.end());
  }
};

std::vector<std::uint8_t> message(std::uint16_t ch, std::uint32_t seq, std::uint64_t t) {
  Bytes m;
  m.u16(ch);
  m.u32(seq);
  m.u64(t);
  m.u64(t);
  m.str("payload");
  Bytes rec;
  rec.record(0x05, m.b);
  return rec.b;
}

std::vector<std::uint8_t> chunk(const std::string& compression, std::uint64_t t,
                                std::vector<std::uint8_t> records) {
  Bytes c;
  c.u64(t);
  c.u64(t);
  c.u64(records.size());
  c.u32(0);  // no CRC
  c.str(compression);
  c.u64(records.size());
  c.b.insert(c.b.end(), records.begin(), records.end());
  return c.b;
}

// The magic, a Header (library "test") and channel 1 ("t", no schema, encoding "raw").
Bytes file_start() {
  Bytes f;
  f.magic();
  Bytes h;
  h.str("");
  h.str("test");
  f.record(0x01, h.b);
  Bytes ch;
  ch.u16(1);
  ch.u16(0);
  ch.str("t");
  ch.str("raw");
  ch.u32(0);
  f.record(0x04, ch.b);
  return f;
}

TEST(McapDamagedByHand, UnknownCompressionSkipsOnlyThatChunk) {
  Bytes f = file_start();
  const std::uint64_t bad_at = f.b.size();
  f.record(0x06, chunk("brotli", 10, message(1, 0, 10)));
  f.record(0x06, chunk("", 20, message(1, 1, 20)));
  // An unknown opcode in the data section: skipped, per the spec.
  f.record(0x80, {1, 2, 3});
  // A message whose inner length runs past its chunk: the chunk is damaged.
  auto inner = message(1, 2, 30);
  test::put_u64(inner, 1, 1000);
  const std::uint64_t bad_inner_at = f.b.size();
  f.record(0x06, chunk("", 30, inner));
  f.record(0x0F, {0, 0, 0, 0});
  Bytes footer;
  footer.u64(0);
  footer.u64(0);
  footer.u32(0);
  f.record(0x02, footer.b);
  f.magic();

  const Result r = read_all(f.b);
  ASSERT_EQ(r.seqs_on_a, std::vector<std::uint32_t>{1});
  ASSERT_EQ(r.damage.size(), 2u) << dump(r.damage);
  EXPECT_EQ(r.damage[0].offset, bad_at);
  EXPECT_EQ(r.damage[0].what, "chunk: unknown compression \"brotli\"; chunk skipped");
  EXPECT_EQ(r.damage[1].offset, bad_inner_at);
  EXPECT_TRUE(has(r.damage[1].what,
                  "record at +0 of its data: Message record (opcode 0x05) "
                  "runs past the chunk's end"))
      << r.damage[1].what;
  Reader reader(f.b);
  EXPECT_FALSE(reader.summarize().finished);  // a footer, but no summary
  EXPECT_EQ(reader.summarize().library, "test");
}

// An uncompressed chunk record with bytes after its data (allowed: readers skip them), with a
// chunk CRC. The data section CRC is assembled from the bytes before the data, the chunk CRC
// and the bytes after: a change anywhere in the record is still seen.
TEST(McapDamagedByHand, DataSectionCrcCoversAStoredChunkRecordWhole) {
  Bytes f = file_start();
  auto records = message(1, 0, 10);
  const auto second = message(1, 1, 20);
  records.insert(records.end(), second.begin(), second.end());
  Bytes c;
  c.u64(10);
  c.u64(30);
  c.u64(records.size());
  c.u32(static_cast<std::uint32_t>(::crc32(0, records.data(), static_cast<uInt>(records.size()))));
  c.str("");
  c.u64(records.size());
  c.b.insert(c.b.end(), records.begin(), records.end());
  c.b.insert(c.b.end(), {7, 7, 7});
  const std::uint64_t chunk_at = f.b.size();
  f.record(0x06, c.b);
  const std::uint64_t data_end = f.b.size();
  Bytes d;
  d.u32(static_cast<std::uint32_t>(::crc32(0, f.b.data(), static_cast<uInt>(f.b.size()))));
  f.record(0x0F, d.b);
  Bytes footer;
  footer.u64(0);
  footer.u64(0);
  footer.u32(0);
  f.record(0x02, footer.b);
  f.magic();

  Result r = read_all(f.b);
  EXPECT_EQ(r.messages, 2u);
  EXPECT_TRUE(r.damage.empty()) << dump(r.damage);

  const std::uint64_t data_at = chunk_at + 9 + 8 + 8 + 8 + 4 + 4 + 8;
  struct Flip {
    const char* where;
    std::uint64_t at;
    std::uint64_t messages;
    bool chunk_crc;
  };
  const Flip flips[] = {
      {"the end time's top byte (the messages stay in range)", chunk_at + 9 + 8 + 7, 2, false},
      {"a byte of the first message", data_at + 9 + 2, 0, true},
      {"a byte after the data", data_at + records.size() + 1, 2, false},
  };
  for (const Flip& flip : flips) {
    SCOPED_TRACE(flip.where);
    auto b = f.b;
    b[flip.at] ^= 0x01;
    r = read_all(b);
    EXPECT_EQ(r.messages, flip.messages);
    ASSERT_EQ(r.damage.size(), flip.chunk_crc ? 2u : 1u) << dump(r.damage);
    if (flip.chunk_crc) {
      EXPECT_EQ(r.damage[0].offset, chunk_at);
      EXPECT_TRUE(has(r.damage[0].what, "chunk CRC mismatch")) << r.damage[0].what;
    }
    EXPECT_EQ(r.damage.back().offset, data_end);
    EXPECT_TRUE(has(r.damage.back().what, "data section CRC mismatch")) << r.damage.back().what;
  }
}

TEST(McapNotARecording, MissingEmptyAndForeignFilesThrowNamingThePath) {
  auto error_of = [](const std::string& p) -> std::string {
    try {
      Reader r(p);
    } catch (const Error& e) {
      return e.what();
    }
    return "no error";
  };
  const std::string missing = test::temp_path("missing.mcap");
  std::filesystem::remove(missing);
  EXPECT_TRUE(has(error_of(missing), "cannot open " + missing + ": No such file"))
      << error_of(missing);

  const std::string empty = test::temp_path("empty.mcap");
  test::spit(empty, {});
  EXPECT_EQ(error_of(empty), empty + " is empty");

  const std::string foreign = test::temp_path("foreign.mcap");
  test::spit(foreign, {'P', 'K', 3, 4, 0, 0, 0, 0, 0, 0});
  EXPECT_EQ(error_of(foreign), foreign +
                                   " is not an MCAP file (magic 50 4b 03 04 00 00 00 00, "
                                   "expected 89 4d 43 41 50 30 0d 0a)");
  const std::string tiny = test::temp_path("tiny.mcap");
  test::spit(tiny, {0x89, 'M'});
  EXPECT_TRUE(has(error_of(tiny), "is not an MCAP file (magic 89 4d,")) << error_of(tiny);
  EXPECT_THROW(Reader(std::vector<std::uint8_t>{}), Error);
  for (const auto& p : {empty, foreign, tiny}) std::filesystem::remove(p);
}

}  // namespace
}  // namespace bcnav::mcap
