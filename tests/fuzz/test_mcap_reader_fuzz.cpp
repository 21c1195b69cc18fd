// Mutation fuzzing of the MCAP reader with the project compiler, through the libFuzzer entry
// point (mcap_reader_fuzz.cpp, which aborts on a broken invariant). The seeds are valid
// recordings of each compression; the mutations are seeded byte flips, truncations, record
// length overwrites, damage inside uncompressed chunks with the chunk CRC disabled (so it
// reaches the record parser inside), inserted and deleted bytes. Deterministic for a seed;
// BCNAV_FUZZ_ITERATIONS runs it longer. Truncations are also checked for what they must
// still deliver: every message of every chunk complete before the cut.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <random>

#include "idl/mcap/mcap.hpp"
#include "tests/fuzz/mcap_fuzz_seeds.hpp"
#include "tests/unit/mcap/mcap_test_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace bcnav::mcap {
namespace {

int iterations() {
  const char* env = std::getenv("BCNAV_FUZZ_ITERATIONS");
  return env != nullptr ? std::max(1, std::atoi(env)) : 20000;
}

std::vector<std::uint8_t> mutate(std::vector<std::uint8_t> b, std::mt19937& rng) {
  auto pick = [&](std::size_t n) {
    return static_cast<std::size_t>(rng() % std::max<std::size_t>(n, 1));
  };
  const auto records = test::walk(b);
  static const std::uint64_t kLengths[] = {
      0, 1, 8, 9, 0xFFFFFFFFull, 1ull << 32, ~0ull, ~0ull - 8, 0x7FFFFFFFFFFFFFFFull};
  switch (rng() % 6) {
    case 0:  // random bytes anywhere
      for (int n = 1 + static_cast<int>(rng() % 8); n > 0; --n)
        b[pick(b.size())] ^= static_cast<std::uint8_t>(1 + rng() % 255);
      break;
    case 1:  // truncation
      b.resize(pick(b.size()));
      break;
    case 2: {  // a record's length field
      if (records.empty()) break;
      const test::TopRecord& r = records[pick(records.size())];
      const std::uint64_t v = rng() % 2 ? kLengths[pick(std::size(kLengths))]
                                        : r.length + static_cast<std::uint64_t>(pick(64)) - 32;
      test::put_u64(b, r.offset + 1, v);
      break;
    }
    case 3: {  // inside an uncompressed chunk, its CRC set to 0 ("not computed")
      std::vector<test::TopRecord> chunks;
      for (const auto& r : records)
        if (r.op == 0x06 && r.length > 40 && b[r.offset + 9 + 28] == 0) chunks.push_back(r);
      if (chunks.empty()) break;
      const test::TopRecord& c = chunks[pick(chunks.size())];
      for (int i = 0; i < 4; ++i) b[c.offset + 9 + 24 + static_cast<std::size_t>(i)] = 0;
      const std::size_t body = c.offset + 9 + 40;  // records of an uncompressed chunk
      const std::size_t n = c.length - 40;
      for (int k = 1 + static_cast<int>(rng() % 3); k > 0; --k) {
        const std::size_t at = body + pick(n);
        if (rng() % 2) {
          b[at] = static_cast<std::uint8_t>(rng());
        } else if (at + 8 <= body + n) {  // an inner length or time field
          test::put_u64(b, at, kLengths[pick(std::size(kLengths))]);
        }
      }
      break;
    }
    case 4: {  // inserted bytes
      const std::size_t at = pick(b.size());
      std::vector<std::uint8_t> ins(1 + pick(16));
      for (auto& x : ins) x = static_cast<std::uint8_t>(rng());
      b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), ins.begin(), ins.end());
      break;
    }
    default: {  // deleted bytes
      const std::size_t at = pick(b.size());
      const std::size_t n = std::min(b.size() - at, 1 + pick(16));
      b.erase(b.begin() + static_cast<std::ptrdiff_t>(at),
              b.begin() + static_cast<std::ptrdiff_t>(at + n));
      break;
    }
  }
  return b;
}

class McapReaderFuzz : public ::testing::Test {
 protected:
  void SetUp() override { seeds_ = fuzz::seeds(scratch_); }
  void TearDown() override { std::filesystem::remove_all(scratch_); }
  const std::string scratch_ = test::temp_path("fuzz_seeds");
  std::vector<std::pair<std::string, std::vector<std::uint8_t>>> seeds_;
};

TEST_F(McapReaderFuzz, SeedsReadCleanly) {
  for (const auto& [name, bytes] : seeds_) {
    SCOPED_TRACE(name);
    Reader r(bytes);
    const Summary s = r.summarize();
    if (name == "killed.mcap") {
      EXPECT_FALSE(s.finished);
      EXPECT_EQ(s.damage.size(), 1u);
    } else {
      EXPECT_TRUE(s.finished) << (s.damage.empty() ? "" : s.damage[0].what);
      EXPECT_EQ(s.messages, name == "single.mcap" ? 1u : name == "empty_recording.mcap" ? 0u : 40u);
    }
    LLVMFuzzerTestOneInput(bytes.data(), bytes.size());
  }
}

TEST_F(McapReaderFuzz, MutatedRecordingsNeverCrashOrThrowUnexpectedly) {
  std::mt19937 rng(20261215);
  const int n = iterations();
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) {
    auto b = seeds_[static_cast<std::size_t>(i) % seeds_.size()].second;
    for (int k = 1 + static_cast<int>(rng() % 3); k > 0 && !b.empty(); --k) b = mutate(b, rng);
    // The entry point aborts on any broken invariant; an escaping exception fails the test.
    ASSERT_NO_THROW(LLVMFuzzerTestOneInput(b.data(), b.size())) << "iteration " << i;
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  RecordProperty("execs_per_second", static_cast<int>(n / std::max(s, 1e-9)));
  std::printf("%d mutated recordings in %.2f s (%.0f/s)\n", n, s, n / std::max(s, 1e-9));
}

TEST_F(McapReaderFuzz, EveryTruncationDeliversEveryCompleteChunk) {
  for (const auto& [name, bytes] : seeds_) {
    if (name == "killed.mcap") continue;
    SCOPED_TRACE(name);
    const auto chunks = test::chunks_of(bytes);
    for (std::size_t cut = 8; cut < bytes.size(); cut += 1 + cut % 97) {
      std::uint64_t expected = 0;
      for (const auto& c : chunks)
        if (c.end <= cut) expected += c.messages;
      Reader r(std::vector<std::uint8_t>(bytes.begin(),
                                         bytes.begin() + static_cast<std::ptrdiff_t>(cut)));
      std::uint64_t got = 0;
      r.read([&](const MessageView&) { return ++got, true; });
      ASSERT_EQ(got, expected) << "cut at " << cut;
      // Any cut loses at least the footer, and says so.
      ASSERT_FALSE(r.damage().empty()) << "cut at " << cut;
    }
  }
}

}  // namespace
}  // namespace bcnav::mcap
