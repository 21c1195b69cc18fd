// The replay buffer: the ring keeps the newest frames, the reservoir a uniform sample of the
// stream, a saved and reloaded buffer continues exactly as the original, and every kind of
// damaged file is refused with its own message while the buffer stays as it was.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "firmware_like/learn/replay_buffer.hpp"
#include "tests/support/temp_files.hpp"

namespace bcnav::fw::learn {
namespace {

constexpr std::size_t kBytes = 48;  // a 4x4 RGB frame
constexpr int kCells = 8;

// Frame number `id`: its bytes and cells say which it is (cells[0] == id, exact in float).
std::vector<std::uint8_t> frame_of(int id, std::size_t bytes = kBytes) {
  std::vector<std::uint8_t> f(bytes);
  for (std::size_t i = 0; i < bytes; ++i) f[i] = static_cast<std::uint8_t>(id * 31 + i * 7);
  return f;
}
std::vector<float> cells_of(int id, int cells = kCells) {
  std::vector<float> c(static_cast<std::size_t>(cells));
  for (int t = 0; t < cells; ++t)
    c[static_cast<std::size_t>(t)] = static_cast<float>(id) + 0.01f * static_cast<float>(t);
  return c;
}
int id_in(const ReplayBuffer& b, int slot) {
  return static_cast<int>(b.target(slot)[0]);
}

void feed(ReplayBuffer& b, int first, int count) {
  for (int id = first; id < first + count; ++id) b.add(frame_of(id), cells_of(id));
}

// Everything observable about a buffer.
struct Snapshot {
  int size, newest;
  std::uint64_t seen;
  std::vector<std::vector<std::uint8_t>> frames;
  std::vector<std::vector<float>> targets;
  bool operator==(const Snapshot&) const = default;
};
Snapshot snapshot(const ReplayBuffer& b) {
  Snapshot s{b.size(), b.newest(), b.seen(), {}, {}};
  for (int i = 0; i < b.size(); ++i) {
    s.frames.emplace_back(b.frame(i).begin(), b.frame(i).end());
    s.targets.emplace_back(b.target(i).begin(), b.target(i).end());
  }
  return s;
}

std::vector<std::uint8_t> read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}
void write_bytes(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

// An independent bitwise CRC-32 (zlib's), to forge files whose header checksum is right.
std::uint32_t crc32_bitwise(const std::uint8_t* p, std::size_t n) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    crc ^= p[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}
void put_u32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void fix_header_crc(std::vector<std::uint8_t>& b) {
  put_u32(b, 92, crc32_bitwise(b.data(), 92));
}

ReplayConfig config(int capacity, ReplayRule rule, std::uint64_t seed = 1) {
  ReplayConfig c;
  c.capacity = capacity;
  c.rule = rule;
  c.seed = seed;
  return c;
}

TEST(ReplayBuffer, ConstructionChecksItsArguments) {
  EXPECT_THROW(ReplayBuffer(config(0, ReplayRule::kRing), kBytes, kCells), std::invalid_argument);
  EXPECT_THROW(ReplayBuffer(config(4, ReplayRule::kRing), 0, kCells), std::invalid_argument);
  EXPECT_THROW(ReplayBuffer(config(4, ReplayRule::kRing), kBytes, 0), std::invalid_argument);
  EXPECT_THROW(ReplayBuffer(config(4, ReplayRule::kRing), kBytes, 25), std::invalid_argument);
  const ReplayBuffer b(config(10, ReplayRule::kReservoir), 12288, 24);
  EXPECT_EQ(b.memory_bytes(), 10u * (12288 + 24 * 4));
  EXPECT_EQ(b.size(), 0);
  EXPECT_EQ(b.capacity(), 10);
  EXPECT_EQ(b.newest(), -1);
  EXPECT_EQ(b.frame_bytes(), 12288u);
  EXPECT_EQ(b.cells(), 24);
}

TEST(ReplayBuffer, RuleNames) {
  EXPECT_STREQ(to_string(ReplayRule::kRing), "ring");
  EXPECT_STREQ(to_string(ReplayRule::kReservoir), "reservoir");
  EXPECT_EQ(parse_replay_rule("ring"), ReplayRule::kRing);
  EXPECT_EQ(parse_replay_rule("reservoir"), ReplayRule::kReservoir);
  EXPECT_FALSE(parse_replay_rule("fifo").has_value());
  EXPECT_FALSE(parse_replay_rule("").has_value());
}

TEST(ReplayBuffer, RingKeepsExactlyTheNewestInOrder) {
  ReplayBuffer b(config(10, ReplayRule::kRing), kBytes, kCells);
  for (int id = 0; id < 25; ++id) {
    EXPECT_EQ(b.add(frame_of(id), cells_of(id)), id % 10);
    EXPECT_EQ(b.newest(), id % 10);
    EXPECT_EQ(b.size(), std::min(id + 1, 10));
  }
  EXPECT_EQ(b.seen(), 25u);
  // Slots 5..9 hold 15..19, slots 0..4 hold 20..24: oldest at the cursor (slot 5).
  for (int slot = 0; slot < 10; ++slot) {
    const int id = slot < 5 ? 20 + slot : 10 + slot;
    EXPECT_EQ(id_in(b, slot), id) << slot;
    const auto f = b.frame(slot);
    EXPECT_EQ(std::vector<std::uint8_t>(f.begin(), f.end()), frame_of(id)) << slot;
    const auto t = b.target(slot);
    EXPECT_EQ(std::vector<float>(t.begin(), t.end()), cells_of(id)) << slot;
  }
}

TEST(ReplayBuffer, ReservoirKeepsAUniformSampleOfTheStream) {
  ReplayBuffer b(config(1000, ReplayRule::kReservoir, 2024), kBytes, kCells);
  int skipped = 0;
  for (int id = 0; id < 10000; ++id) {
    const int slot = b.add(frame_of(id), cells_of(id));
    if (id < 1000) {
      EXPECT_EQ(slot, id);
    }
    if (slot < 0) {
      ++skipped;
    } else {
      ASSERT_EQ(id_in(b, slot), id);
      ASSERT_EQ(b.newest(), slot);
    }
  }
  EXPECT_EQ(b.size(), 1000);
  EXPECT_EQ(b.seen(), 10000u);
  // Expected stored: 1000; expected kept from the 9000 later offers: 1000 * ln(10) = 2303.
  EXPECT_NEAR(10000 - skipped - 1000, 2303, 150);
  std::array<int, 10> decile{};
  for (int slot = 0; slot < b.size(); ++slot) {
    const auto f = b.frame(slot);
    const int id = id_in(b, slot);
    ASSERT_EQ(std::vector<std::uint8_t>(f.begin(), f.end()), frame_of(id));
    ++decile[static_cast<std::size_t>(id / 1000)];
  }
  for (int d = 0; d < 10; ++d) EXPECT_NEAR(decile[static_cast<std::size_t>(d)], 100, 35) << d;
}

TEST(ReplayBuffer, SampleIsUniformOverStoredSlots) {
  ReplayBuffer b(config(16, ReplayRule::kRing), kBytes, kCells);
  nn::Rng rng(9);
  EXPECT_THROW(b.sample(rng), std::logic_error);
  feed(b, 0, 10);
  std::array<int, 10> hits{};
  for (int i = 0; i < 100000; ++i) {
    const int slot = b.sample(rng);
    ASSERT_GE(slot, 0);
    ASSERT_LT(slot, 10);
    ++hits[static_cast<std::size_t>(slot)];
  }
  for (const int h : hits) EXPECT_NEAR(h, 10000, 500);
}

TEST(ReplayBuffer, BadArgumentsThrowAndChangeNothing) {
  ReplayBuffer b(config(4, ReplayRule::kReservoir), kBytes, kCells);
  feed(b, 0, 2);
  const Snapshot before = snapshot(b);
  EXPECT_THROW(b.add(frame_of(9, kBytes - 1), cells_of(9)), std::invalid_argument);
  EXPECT_THROW(b.add(frame_of(9), cells_of(9, kCells + 1)), std::invalid_argument);
  EXPECT_EQ(snapshot(b), before);
  EXPECT_THROW(b.frame(2), std::out_of_range);
  EXPECT_THROW(b.target(-1), std::out_of_range);
}

class ReplayFile : public ::testing::TestWithParam<ReplayRule> {};

TEST_P(ReplayFile, RoundTripIsBitExactAndContinuesIdentically) {
  const std::string path = test::temp_path(std::string("round_trip_") + to_string(GetParam()));
  ReplayBuffer original(config(50, GetParam(), 77), kBytes, kCells);
  feed(original, 0, 120);
  ASSERT_FALSE(original.save(path).has_value());
  // The file holds the stored frames only: header, frames, cells, CRC.
  EXPECT_EQ(read_bytes(path).size(), 96u + 50 * kBytes + 50 * kCells * 4 + 4);

  ReplayBuffer reloaded(config(50, GetParam(), 12345), kBytes, kCells);  // another seed
  feed(reloaded, 500, 7);
  ASSERT_FALSE(reloaded.load(path).has_value());
  EXPECT_EQ(snapshot(reloaded), snapshot(original));

  for (int id = 1000; id < 1300; ++id) {
    ASSERT_EQ(reloaded.add(frame_of(id), cells_of(id)), original.add(frame_of(id), cells_of(id)))
        << id;
  }
  EXPECT_EQ(snapshot(reloaded), snapshot(original));
}

TEST_P(ReplayFile, EmptyAndPartlyFilledBuffersRoundTrip) {
  const std::string path = test::temp_path(std::string("partial_") + to_string(GetParam()));
  ReplayBuffer original(config(8, GetParam()), kBytes, kCells);
  ASSERT_FALSE(original.save(path).has_value());
  ReplayBuffer reloaded(config(8, GetParam()), kBytes, kCells);
  feed(reloaded, 0, 3);
  ASSERT_FALSE(reloaded.load(path).has_value());
  EXPECT_EQ(snapshot(reloaded), snapshot(original));

  feed(original, 0, 5);
  ASSERT_FALSE(original.save(path).has_value());
  ASSERT_FALSE(reloaded.load(path).has_value());
  EXPECT_EQ(snapshot(reloaded), snapshot(original));
  for (int id = 10; id < 30; ++id) {
    ASSERT_EQ(reloaded.add(frame_of(id), cells_of(id)), original.add(frame_of(id), cells_of(id)));
  }
  EXPECT_EQ(snapshot(reloaded), snapshot(original));
}

INSTANTIATE_TEST_SUITE_P(Rules, ReplayFile,
                         ::testing::Values(ReplayRule::kRing, ReplayRule::kReservoir),
                         [](const ::testing::TestParamInfo<ReplayRule>& rule) {
                           return std::string(to_string(rule.param));
                         });

TEST(ReplayBuffer, RingFileIntoAnotherCapacityKeepsTheNewest) {
  const std::string path = test::temp_path("ring_capacity");
  ReplayBuffer ring(config(10, ReplayRule::kRing), kBytes, kCells);
  feed(ring, 0, 25);  // holds 15..24
  ASSERT_FALSE(ring.save(path).has_value());

  ReplayBuffer smaller(config(5, ReplayRule::kRing), kBytes, kCells);
  ASSERT_FALSE(smaller.load(path).has_value());
  ASSERT_EQ(smaller.size(), 5);
  EXPECT_EQ(smaller.seen(), 25u);
  for (int slot = 0; slot < 5; ++slot) EXPECT_EQ(id_in(smaller, slot), 20 + slot);
  EXPECT_EQ(smaller.newest(), 4);
  EXPECT_EQ(smaller.add(frame_of(25), cells_of(25)), 0);  // overwrites the oldest, 20

  ReplayBuffer larger(config(20, ReplayRule::kRing), kBytes, kCells);
  ASSERT_FALSE(larger.load(path).has_value());
  ASSERT_EQ(larger.size(), 10);
  for (int slot = 0; slot < 10; ++slot) EXPECT_EQ(id_in(larger, slot), 15 + slot);
  EXPECT_EQ(larger.newest(), 9);
  EXPECT_EQ(larger.add(frame_of(25), cells_of(25)), 10);
}

TEST(ReplayBuffer, ReservoirFileIntoASmallerCapacityKeepsTheFirstSlots) {
  const std::string path = test::temp_path("reservoir_capacity");
  ReplayBuffer big(config(10, ReplayRule::kReservoir), kBytes, kCells);
  feed(big, 0, 40);
  ASSERT_FALSE(big.save(path).has_value());
  ReplayBuffer small(config(4, ReplayRule::kReservoir), kBytes, kCells);
  ASSERT_FALSE(small.load(path).has_value());
  ASSERT_EQ(small.size(), 4);
  EXPECT_EQ(small.seen(), 40u);
  for (int slot = 0; slot < 4; ++slot) EXPECT_EQ(id_in(small, slot), id_in(big, slot));
}

// A buffer with content of its own, to check that a refused file leaves it as it was.
class DamagedReplayFile : public ::testing::Test {
 protected:
  void SetUp() override {
    ReplayBuffer source(config(6, ReplayRule::kReservoir, 5), kBytes, kCells);
    feed(source, 0, 20);
    good_path_ = test::temp_path(
        "good_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    ASSERT_FALSE(source.save(good_path_).has_value());
    good_ = read_bytes(good_path_);
    feed(target_, 100, 9);
    feed(twin_, 100, 9);
    before_ = snapshot(target_);
  }

  // Loads `bytes` into target_ and expects an error naming the path and `what`, and target_
  // unchanged - its contents and its generator (it goes on exactly as its twin).
  void expect_refused(const std::vector<std::uint8_t>& bytes, const std::string& what,
                      const std::string& label) {
    const std::string path = test::temp_path("damaged");
    write_bytes(path, bytes);
    const auto error = target_.load(path);
    ASSERT_TRUE(error.has_value()) << label;
    EXPECT_NE(error->find(path), std::string::npos) << label << ": " << *error;
    EXPECT_NE(error->find(what), std::string::npos) << label << ": " << *error;
    EXPECT_EQ(snapshot(target_), before_) << label;
    for (int id = 200; id < 220; ++id) {
      ASSERT_EQ(target_.add(frame_of(id), cells_of(id)), twin_.add(frame_of(id), cells_of(id)))
          << label;
    }
    EXPECT_EQ(snapshot(target_), snapshot(twin_)) << label;
    before_ = snapshot(target_);
  }

  std::string good_path_;
  std::vector<std::uint8_t> good_;
  ReplayBuffer target_{config(6, ReplayRule::kReservoir, 99), kBytes, kCells};
  ReplayBuffer twin_{config(6, ReplayRule::kReservoir, 99), kBytes, kCells};
  Snapshot before_;
};

TEST_F(DamagedReplayFile, TheUndamagedFileLoads) {
  ReplayBuffer b(config(6, ReplayRule::kReservoir), kBytes, kCells);
  EXPECT_FALSE(b.load(good_path_).has_value());
  EXPECT_EQ(b.seen(), 20u);
}

TEST_F(DamagedReplayFile, MissingFile) {
  const std::string path = test::temp_path("never_written");
  const auto error = target_.load(path);
  ASSERT_TRUE(error.has_value());
  EXPECT_NE(error->find(path + ": cannot be opened"), std::string::npos) << *error;
  EXPECT_EQ(snapshot(target_), before_);
}

TEST_F(DamagedReplayFile, TruncatedAnywhere) {
  const std::size_t data = 96;
  const std::size_t cells_at = data + 6 * kBytes;
  for (const std::size_t keep :
       {std::size_t{0}, std::size_t{5}, std::size_t{8}, std::size_t{50}, std::size_t{95}, data,
        data + 100, cells_at, cells_at + 7, good_.size() - 4, good_.size() - 1}) {
    const std::vector<std::uint8_t> cut(good_.begin(), good_.begin() + static_cast<long>(keep));
    expect_refused(cut, "truncated at byte " + std::to_string(keep),
                   "kept " + std::to_string(keep));
  }
}

TEST_F(DamagedReplayFile, FlippedBytes) {
  for (const std::size_t at :
       {std::size_t{100}, std::size_t{96 + 6 * kBytes + 3}, good_.size() - 2}) {
    std::vector<std::uint8_t> bad = good_;
    bad[at] ^= 0x10;
    expect_refused(bad, ": corrupt (CRC)", "byte " + std::to_string(at));
  }
  for (const std::size_t at :
       {std::size_t{12}, std::size_t{30}, std::size_t{60}, std::size_t{93}}) {
    std::vector<std::uint8_t> bad = good_;
    bad[at] ^= 0x01;
    expect_refused(bad, "corrupt header (CRC)", "header byte " + std::to_string(at));
  }
}

TEST_F(DamagedReplayFile, WrongMagic) {
  std::vector<std::uint8_t> bad = good_;
  bad[0] = 'X';
  expect_refused(bad, "not a replay file", "magic");
  expect_refused({'h', 'e', 'l', 'l', 'o'}, "not a replay file", "text");
}

TEST_F(DamagedReplayFile, TrailingBytes) {
  std::vector<std::uint8_t> bad = good_;
  bad.push_back(0);
  bad.push_back(0);
  expect_refused(bad, "2 bytes of trailing data", "trailing");
}

TEST_F(DamagedReplayFile, OtherVersionAndInconsistentHeaders) {
  std::vector<std::uint8_t> bad = good_;
  put_u32(bad, 8, 2);
  fix_header_crc(bad);
  expect_refused(bad, "format version 2, this build reads 1", "version");

  bad = good_;
  put_u32(bad, 36, 7);  // size 7 of capacity 6
  fix_header_crc(bad);
  expect_refused(bad, "inconsistent header (size 7 of capacity 6)", "size");

  bad = good_;
  put_u32(bad, 32, 9);  // rule
  fix_header_crc(bad);
  expect_refused(bad, "inconsistent header (unknown rule 9)", "rule");

  bad = good_;
  for (std::size_t i = 56; i < 88; ++i) bad[i] = 0;  // generator state
  fix_header_crc(bad);
  expect_refused(bad, "generator state all zero", "state");
}

TEST(ReplayBuffer, AnotherFrameSizeOrCellCountIsRefused) {
  const std::string path = test::temp_path("frames_64");
  ReplayBuffer small(config(3, ReplayRule::kRing), 64 * 64 * 3, kCells);
  small.add(frame_of(1, 64 * 64 * 3), cells_of(1));
  ASSERT_FALSE(small.save(path).has_value());

  ReplayBuffer big(config(3, ReplayRule::kRing), 128 * 128 * 3, kCells);
  const auto e = big.load(path);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(*e,
            "replay file " + path + ": holds 64x64 frames (12288 bytes), this buffer takes 49152");
  EXPECT_EQ(big.size(), 0);
  EXPECT_EQ(big.seen(), 0u);

  ReplayBuffer other_cells(config(3, ReplayRule::kRing), 64 * 64 * 3, 12);
  const auto c = other_cells.load(path);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(*c, "replay file " + path + ": holds 8 cells per frame, this buffer takes 12");
  EXPECT_EQ(other_cells.size(), 0);
}

TEST(ReplayBuffer, SaveIntoAMissingFolderSaysWhere) {
  const ReplayBuffer b(config(3, ReplayRule::kRing), kBytes, kCells);
  const std::string path = test::temp_path("no/such/folder/replay.bin");
  const auto e = b.save(path);
  ASSERT_TRUE(e.has_value());
  EXPECT_NE(e->find(path + ".tmp: cannot be created"), std::string::npos) << *e;
}

}  // namespace
}  // namespace bcnav::fw::learn
