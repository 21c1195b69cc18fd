// The writer and the reader reuse their chunk buffers and compression contexts: once the
// first chunks have sized them, further chunks of the same size allocate no large block.
// (Blocks that large are what glibc gives back to the kernel and faults in again, chunk after
// chunk: the cost this guards against.) The test replaces the C allocator's entry points to
// count blocks of 64 KiB or more (tests/support/alloc_counter), so it is its own binary, not
// built under sanitizers.
#include <gtest/gtest.h>

#include <random>

#include "tests/support/alloc_counter.hpp"
#include "tests/unit/mcap/mcap_test_util.hpp"

namespace bcnav::mcap {
namespace {

using bcnav::test::large_heap_allocations;

// 20,000-byte messages, half seeded noise: every 1 MiB chunk holds 53 of them and has the same
// size, compressed or not.
std::vector<std::uint8_t> payload(std::mt19937& rng) {
  std::vector<std::uint8_t> b(20'000);
  for (std::size_t k = 0; k < b.size(); ++k)
    b[k] = static_cast<std::uint8_t>(k % 2 == 0 ? rng() : k);
  return b;
}

class McapAlloc : public ::testing::TestWithParam<Compression> {};

TEST_P(McapAlloc, WriterChunksAfterTheFirstAllocateNoLargeBlock) {
  const std::string path = test::temp_path("alloc_w_" + std::string(name_of(GetParam())));
  WriterOptions o;
  o.compression = GetParam();
  Writer w(path, o);
  const auto ch = w.add_channel(0, "t", "raw");
  std::mt19937 rng(5);
  const auto data = payload(rng);
  std::uint32_t seq = 0;
  auto write = [&](int n) {
    for (int i = 0; i < n; ++i, ++seq) w.write(ch, seq, 1'000'000ull * seq, 0, data);
  };
  write(2 * 53);  // two chunks: buffers and contexts sized
  const std::size_t before = large_heap_allocations();
  write(10 * 53);
  EXPECT_EQ(large_heap_allocations() - before, 0u) << "in 10 chunks";
  w.close();
  std::filesystem::remove(path);
}

TEST_P(McapAlloc, ReaderChunksAfterTheFirstAllocateNoLargeBlock) {
  const std::string path = test::temp_path("alloc_r_" + std::string(name_of(GetParam())));
  {
    WriterOptions o;
    o.compression = GetParam();
    Writer w(path, o);
    const auto ch = w.add_channel(0, "t", "raw");
    std::mt19937 rng(6);
    const auto data = payload(rng);
    for (std::uint32_t i = 0; i < 20 * 53; ++i) w.write(ch, i, 1'000'000ull * i, 0, data);
  }
  // The buffer of the record being read grows to exactly its size: again only for a chunk
  // larger than every one before it (compressed chunks differ by a few bytes).
  const auto chunks = test::chunks_of(test::slurp(path));
  ASSERT_EQ(chunks.size(), 20u);
  std::size_t larger = 0;
  std::uint64_t largest = 0;
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    const std::uint64_t length = chunks[i].end - chunks[i].offset;
    if (i >= 2 && length > largest) ++larger;
    largest = std::max(largest, length);
  }
  Reader r(path);
  // Counted from the last message of chunk 2 on, i.e. over reading chunks 3 to 20.
  std::size_t at_chunk_3 = 0;
  auto read = [&] {
    std::uint64_t n = 0;
    r.read([&](const MessageView&) {
      if (++n == 2 * 53) at_chunk_3 = large_heap_allocations();
      return true;
    });
    EXPECT_EQ(n, 20u * 53u);
    EXPECT_TRUE(r.damage().empty());
  };
  read();
  EXPECT_LE(large_heap_allocations() - at_chunk_3, larger) << "in chunks 3 to 20";
  const std::size_t before = large_heap_allocations();
  read();
  EXPECT_EQ(large_heap_allocations() - before, 0u) << "reading the file again";
  std::filesystem::remove(path);
}

INSTANTIATE_TEST_SUITE_P(Compressions, McapAlloc,
                         ::testing::Values(Compression::kNone, Compression::kZstd,
                                           Compression::kLz4),
                         [](const auto& param_info) {
                           return std::string(name_of(param_info.param));
                         });

}  // namespace
}  // namespace bcnav::mcap
