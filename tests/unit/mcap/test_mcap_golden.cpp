// The writer's bytes do not change: a fixed recording (three channels, messages from 0 bytes
// to 40 KB, chunks closed by size, by log-time span and by flush(), a schema and a channel
// added mid-way, metadata, log times out of order inside chunks) is written with each
// compression and its digest compared with the one the writer produced before its buffers
// were reworked. The writer is deterministic: it writes no clock or anything else of its own.
//
// zstd and lz4 output depends on the library version, so their digests hold for the versions
// they were made with; with others those cases skip, visibly.
#include <gtest/gtest.h>
#include <lz4.h>
#include <zstd.h>

#include <cinttypes>
#include <cstdio>
#include <random>

#include "tests/unit/mcap/mcap_test_util.hpp"

namespace bcnav::mcap {
namespace {

struct Golden {
  Compression compression;
  std::uint64_t size;
  std::uint64_t fnv1a;
};

// Made with the writer of before (one chunk copy per compression, two CRC passes).
constexpr Golden kGoldens[] = {
    {Compression::kNone, 3125577, 0xcf74c18d291ca1eeull},
    {Compression::kZstd, 1005015, 0x78390a5eb9dc2947ull},
    {Compression::kLz4, 1090122, 0x11779f5a8615468bull},
};
constexpr unsigned kZstdVersion = 10504;  // 1.5.4
constexpr int kLz4Version = 10904;        // 1.9.4

std::uint64_t fnv1a(const std::vector<std::uint8_t>& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (std::uint8_t b : bytes) {
    h ^= b;
    h *= 0x100000001b3ull;
  }
  return h;
}

void write_fixed(const std::string& path, Compression c) {
  WriterOptions o;
  o.compression = c;
  o.chunk_bytes = 64 * 1024;
  o.chunk_span_ns = 50'000'000;  // 50 messages
  o.profile = "bcnav";
  Writer w(path, o);
  const auto s1 = w.add_schema("bcnav::msg::A", "omgidl", "struct A { int32 x; };");
  std::uint16_t ch[3] = {
      w.add_channel(s1, "bcnav/a", "cdr", {{"depth", "10"}, {"qos", "reliable"}}),
      w.add_channel(0, "bcnav/raw", "raw"), 0};
  w.add_metadata("recording", {{"robot", "bcnav-sim"}, {"seed", "7"}});
  std::mt19937 rng(99);
  const std::size_t sizes[] = {0, 3, 60, 5800, 40000};
  std::vector<std::uint8_t> data;
  for (std::uint32_t i = 0; i < 400; ++i) {
    if (i == 150) {
      const auto s2 = w.add_schema("bcnav::msg::B", "omgidl", "struct B { octet y[4]; };");
      ch[2] = w.add_channel(s2, "bcnav/b", "cdr");
    }
    if (i == 250) w.flush();
    if (i == 300) w.add_metadata("mid", {{"i", "300"}});
    const std::uint16_t channel = ch[i % 3] != 0 ? ch[i % 3] : ch[0];
    data.resize(sizes[rng() % std::size(sizes)]);
    // Runs of counting bytes (compressible) and, one message in four, seeded noise.
    const bool noise = rng() % 4 == 0;
    for (std::size_t k = 0; k < data.size(); ++k)
      data[k] = static_cast<std::uint8_t>(noise || k % 64 == 0 ? rng() : data[k - 1] + 1);
    // 1 ms apart, every 7th message 3 ms early and every 11th at its predecessor's time:
    // message indexes sort them, equal times keep file order.
    std::uint64_t log = 1'760'000'000'000'000'000ull + 1'000'000ull * i;
    if (i % 7 == 6) log -= 3'000'000;
    if (i % 11 == 10) log -= 1'000'000;
    w.write(channel, i, log, log - 250'000, data);
  }
  w.close();
}

class McapGolden : public ::testing::TestWithParam<Golden> {};

TEST_P(McapGolden, WriterOutputIsByteIdentical) {
  const Golden g = GetParam();
  if (g.compression == Compression::kZstd && ZSTD_versionNumber() != kZstdVersion)
    GTEST_SKIP() << "digest made with zstd " << kZstdVersion << ", this is "
                 << ZSTD_versionNumber();
  if (g.compression == Compression::kLz4 && LZ4_versionNumber() != kLz4Version)
    GTEST_SKIP() << "digest made with lz4 " << kLz4Version << ", this is " << LZ4_versionNumber();
  const std::string path = test::temp_path("golden_" + std::string(name_of(g.compression)));
  write_fixed(path, g.compression);
  const auto bytes = test::slurp(path);
  std::filesystem::remove(path);
  char got[64];
  std::snprintf(got, sizeof got, "size %zu, fnv1a 0x%016" PRIx64, bytes.size(), fnv1a(bytes));
  EXPECT_EQ(bytes.size(), g.size) << got;
  EXPECT_EQ(fnv1a(bytes), g.fnv1a) << got;

  Reader r(bytes);
  std::uint64_t n = 0;
  r.read([&](const MessageView&) {
    ++n;
    return true;
  });
  EXPECT_EQ(n, 400u);
  EXPECT_TRUE(r.damage().empty()) << r.damage().front().offset << ": " << r.damage().front().what;
  EXPECT_GE(test::chunks_of(bytes).size(), 10u);
}

INSTANTIATE_TEST_SUITE_P(Compressions, McapGolden, ::testing::ValuesIn(kGoldens),
                         [](const auto& param_info) {
                           return std::string(name_of(param_info.param.compression));
                         });

}  // namespace
}  // namespace bcnav::mcap
