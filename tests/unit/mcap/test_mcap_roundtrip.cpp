// Writer -> Reader round trips for each chunk compression: schemas, channels, metadata and
// every message (0 bytes to 200 KB) come back exactly, across several chunks, and the summary
// of a closed file is complete and consistent.
#include <gtest/gtest.h>

#include "tests/unit/mcap/mcap_test_util.hpp"

namespace bcnav::mcap {
namespace {

using test::Sent;

class McapRoundTrip : public ::testing::TestWithParam<Compression> {};

TEST_P(McapRoundTrip, EverythingComesBackExactly) {
  const std::string path = test::temp_path(std::string("rt_") + std::string(name_of(GetParam())));
  const std::vector<Sent> sent = test::write_reference(path, GetParam());
  const auto bytes = test::slurp(path);
  const auto chunks = test::chunks_of(bytes);
  ASSERT_GE(chunks.size(), 5u);  // 120 messages of ~40 KB average at 256 KiB per chunk

  Reader r(path);
  std::vector<Sent> got;
  r.read([&](const MessageView& m) {
    got.push_back({m.channel_id,
                   m.sequence,
                   m.log_time_ns,
                   m.publish_time_ns,
                   {m.data.begin(), m.data.end()}});
    return true;
  });
  EXPECT_TRUE(r.damage().empty()) << r.damage().front().offset << ": " << r.damage().front().what;
  ASSERT_EQ(got.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(got[i].channel, sent[i].channel);
    EXPECT_EQ(got[i].seq, sent[i].seq);
    EXPECT_EQ(got[i].log, sent[i].log);
    EXPECT_EQ(got[i].pub, sent[i].pub);
    EXPECT_EQ(got[i].data, sent[i].data);
  }
  ASSERT_EQ(r.schemas().size(), 2u);
  EXPECT_EQ(r.schema(1)->name, "bcnav::msg::A");
  EXPECT_EQ(r.schema(2)->data, "struct B { octet y[4]; };");
  ASSERT_EQ(r.channels().size(), 3u);
  EXPECT_EQ(r.channel(1)->topic, "bcnav/a");
  EXPECT_EQ(r.channel(1)->metadata.at("qos"), "reliable");
  EXPECT_EQ(r.channel(3)->schema_id, 0);
  EXPECT_EQ(r.channel(3)->message_encoding, "raw");
  ASSERT_EQ(r.metadata().size(), 1u);
  EXPECT_EQ(r.metadata()[0].name, "recording");
  EXPECT_EQ(r.metadata()[0].entries.at("seed"), "7");

  const Summary s = r.summarize();
  EXPECT_TRUE(s.finished);
  EXPECT_EQ(s.profile, "bcnav");
  EXPECT_EQ(s.library, "bcnav");
  EXPECT_EQ(s.messages, 120u);
  EXPECT_EQ(s.chunks, chunks.size());
  ASSERT_EQ(s.chunks_by_compression.size(), 1u);
  EXPECT_EQ(s.chunks_by_compression.begin()->first, name_of(GetParam()));
  EXPECT_EQ(s.chunks_by_compression.begin()->second, chunks.size());
  EXPECT_GT(s.chunk_bytes_uncompressed, 120u * 1000u);
  if (GetParam() == Compression::kNone) {
    EXPECT_EQ(s.chunk_bytes_compressed, s.chunk_bytes_uncompressed);
  }
  EXPECT_EQ(s.start_ns, 1'000'000'000u);
  EXPECT_EQ(s.end_ns, 1'000'000'000u + 119u * 10'000'000u);
  ASSERT_EQ(s.channels.size(), 3u);
  for (const ChannelSummary& c : s.channels) {
    std::uint64_t n = 0, b = 0, first = ~0ull, last = 0;
    for (const Sent& m : sent)
      if (m.channel == c.channel.id) {
        ++n;
        b += m.data.size();
        first = std::min(first, m.log);
        last = std::max(last, m.log);
      }
    EXPECT_EQ(c.messages, n);
    EXPECT_EQ(c.bytes, b);
    EXPECT_EQ(c.first_log_time_ns, first);
    EXPECT_EQ(c.last_log_time_ns, last);
  }
  std::filesystem::remove(path);
}

TEST_P(McapRoundTrip, ReadingTheSameBytesFromMemoryGivesTheSame) {
  const std::string path = test::temp_path(std::string("mem_") + std::string(name_of(GetParam())));
  const std::vector<Sent> sent = test::write_reference(path, GetParam(), 30);
  Reader r(test::slurp(path));
  std::size_t i = 0;
  r.read([&](const MessageView& m) {
    EXPECT_EQ(std::vector<std::uint8_t>(m.data.begin(), m.data.end()), sent[i].data);
    ++i;
    return true;
  });
  EXPECT_EQ(i, 30u);
  EXPECT_TRUE(r.damage().empty());
  std::filesystem::remove(path);
}

INSTANTIATE_TEST_SUITE_P(Compressions, McapRoundTrip,
                         ::testing::Values(Compression::kNone, Compression::kZstd,
                                           Compression::kLz4),
                         [](const auto& param_info) {
                           return std::string(name_of(param_info.param));
                         });

TEST(McapWriter, ChunkClosesWhenItsLogTimeSpanIsExceeded) {
  const std::string path = test::temp_path("span");
  WriterOptions o;
  o.chunk_span_ns = 100'000'000;  // 100 ms
  {
    Writer w(path, o);
    const auto ch = w.add_channel(0, "t", "raw");
    const std::uint8_t b[4] = {1, 2, 3, 4};
    // 50 messages 10 ms apart: chunks [0,100] [110,210] [220,320] [330,430] [440,490] ms.
    for (std::uint32_t i = 0; i < 50; ++i) w.write(ch, i, 10'000'000ull * i, 0, b);
    EXPECT_EQ(w.messages(), 50u);
  }
  const auto chunks = test::chunks_of(test::slurp(path));
  ASSERT_EQ(chunks.size(), 5u);
  EXPECT_EQ(chunks[0].messages, 11u);
  EXPECT_EQ(chunks[4].messages, 6u);
  EXPECT_EQ(Reader(path).summarize().chunks, 5u);
  std::filesystem::remove(path);
}

TEST(McapWriter, EveryClosedChunkIsOnDiskAtOnce) {
  const std::string path = test::temp_path("flushed");
  WriterOptions o;
  o.chunk_bytes = 1000;
  Writer w(path, o);
  const auto ch = w.add_channel(0, "t", "raw");
  std::vector<std::uint8_t> b(600, 7);
  w.write(ch, 0, 1, 1, b);
  w.write(ch, 1, 2, 2, b);  // 2 x (600 + 31) >= 1000: the chunk closes
  EXPECT_EQ(std::filesystem::file_size(path), w.bytes_on_disk());
  const auto chunks = test::chunks_of(test::slurp(path));
  ASSERT_EQ(chunks.size(), 1u);
  EXPECT_EQ(chunks[0].messages, 2u);
  w.write(ch, 2, 3, 3, b);  // the open chunk stays in memory until flush()
  const auto before = std::filesystem::file_size(path);
  w.flush();
  EXPECT_GT(std::filesystem::file_size(path), before);
  w.close();
  std::filesystem::remove(path);
}

TEST(McapWriter, UnwritablePathThrowsNamingIt) {
  try {
    Writer w("/nonexistent-dir/x.mcap", {});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open /nonexistent-dir/x.mcap"), std::string::npos)
        << e.what();
  }
}

TEST(McapWriter, DiskFullThrowsNamingThePath) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  WriterOptions o;
  o.chunk_bytes = 100;
  try {
    Writer w("/dev/full", o);
    const auto ch = w.add_channel(0, "t", "raw");
    std::vector<std::uint8_t> b(5000, 1);
    w.write(ch, 0, 0, 0, b);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write /dev/full"), std::string::npos) << e.what();
  }
}

TEST(McapCompression, NamesParseBack) {
  for (Compression c : {Compression::kNone, Compression::kZstd, Compression::kLz4})
    EXPECT_EQ(parse_compression(name_of(c)), c);
  EXPECT_FALSE(parse_compression("brotli"));
}

}  // namespace
}  // namespace bcnav::mcap

namespace bcnav::mcap {
namespace {

TEST(McapReader, UnknownSchemaEncodingIsDeliveredNotDamage) {
  const std::string path = test::temp_path("encoding");
  {
    Writer w(path, {});
    const auto s = w.add_schema("x.Y", "no-such-encoding", "whatever");
    const auto ch = w.add_channel(s, "t", "no-such-message-encoding");
    const std::uint8_t b[3] = {1, 2, 3};
    w.write(ch, 0, 5, 5, b);
  }
  Reader r(path);
  const Summary s = r.summarize();
  EXPECT_TRUE(s.finished);
  EXPECT_TRUE(s.damage.empty());
  EXPECT_EQ(s.messages, 1u);
  ASSERT_EQ(s.schemas.size(), 1u);
  EXPECT_EQ(s.schemas[0].encoding, "no-such-encoding");
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace bcnav::mcap
