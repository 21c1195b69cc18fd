// Mutation fuzzing of the weights-file loader. A valid file of a small network is damaged in
// seeded ways - random bytes, header fields rewritten with the header checksum fixed up (so
// the damage reaches the architecture and size checks), payload values rewritten with the
// payload checksum fixed up (so it reaches the finiteness check), truncation and extension -
// and loaded. Every outcome must be a success with finite weights or a WeightsError naming the
// file, with the network untouched; any crash, hang or other exception fails. Deterministic
// for a seed; BCNAV_FUZZ_ITERATIONS runs it longer.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "tests/unit/nn/network/tiny_nets.hpp"

namespace bcnav::fw::nn {
namespace {

using test::kTiny;

int iterations() {
  const char* env = std::getenv("BCNAV_FUZZ_ITERATIONS");
  return env != nullptr ? std::max(1, std::atoi(env)) : 2000;
}

std::vector<std::uint8_t> read(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

void write(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

void put_u32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
  std::memcpy(b.data() + at, &v, 4);
}

// The checksums the file format keeps (nn/weights_file.hpp): header bytes 0..59 at 60, the
// payload at 52.
void fix_header_crc(std::vector<std::uint8_t>& b) {
  put_u32(b, 60, crc32({b.data(), 60}));
}
void fix_payload_crc(std::vector<std::uint8_t>& b) {
  put_u32(b, 52, crc32({b.data() + 64, b.size() - 64}));
  fix_header_crc(b);
}

std::vector<std::uint8_t> mutate(std::vector<std::uint8_t> b, std::mt19937& rng) {
  auto pick = [&](std::size_t n) {
    return static_cast<std::size_t>(rng() % std::max<std::size_t>(n, 1));
  };
  static const std::uint32_t kValues[] = {0u,          1u,         2u,          3u,
                                          16u,         255u,       0x7FFFFFFFu, 0x80000000u,
                                          0xFFFFFFFFu, 0x7FC00000u /* NaN as float */};
  switch (rng() % 5) {
    case 0:  // random bytes anywhere
      for (int n = 1 + static_cast<int>(rng() % 4); n > 0; --n)
        b[pick(b.size())] ^= static_cast<std::uint8_t>(1 + rng() % 255);
      break;
    case 1: {  // a header field, checksum fixed so the damage gets past it
      const std::size_t at = 8 + 4 * pick(13);  // version .. value count
      put_u32(b, at,
              rng() % 2 ? kValues[pick(std::size(kValues))] : static_cast<std::uint32_t>(rng()));
      fix_header_crc(b);
      break;
    }
    case 2: {  // a payload value, checksum fixed
      const std::size_t at = 64 + 4 * pick((b.size() - 64) / 4);
      put_u32(b, at,
              rng() % 2 ? kValues[pick(std::size(kValues))] : static_cast<std::uint32_t>(rng()));
      fix_payload_crc(b);
      break;
    }
    case 3:  // truncated
      b.resize(pick(b.size()));
      break;
    default:  // extended
      for (int n = 1 + static_cast<int>(pick(100)); n > 0; --n)
        b.push_back(static_cast<std::uint8_t>(rng()));
      break;
  }
  return b;
}

TEST(WeightsFileFuzz, DamagedFilesLoadOrAreRefusedCleanly) {
  const auto dir =
      std::filesystem::temp_directory_path() /
      ("bcnav_weights_fuzz_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::create_directories(dir);
  const std::string good = (dir / "good.bcw").string();
  const std::string path = (dir / "damaged.bcw").string();

  Network<kTiny> source(NetworkOptions{});
  source.train(test::random_image(kTiny, 1), test::random_target(kTiny, 2));
  ASSERT_FALSE(source.save(good).has_value());
  const auto original = read(good);

  Network<kTiny> target(NetworkOptions{.seed = 5});
  std::mt19937 rng(20261215);
  int refused = 0, loaded = 0;
  std::map<WeightsError::Kind, int> kinds;
  for (int i = 0; i < iterations(); ++i) {
    const auto damaged = mutate(original, rng);
    write(path, damaged);
    const std::vector<float> before(target.params().begin(), target.params().end());
    const auto e = target.load(path);
    if (e) {
      ++refused;
      ++kinds[e->kind];
      ASSERT_NE(e->message.find(path), std::string::npos)
          << "iteration " << i << ": " << e->message;
      ASSERT_TRUE(std::equal(before.begin(), before.end(), target.params().begin()))
          << "iteration " << i << ": a refused file changed the network (" << e->message << ")";
    } else {
      ++loaded;
      for (const float v : target.params()) ASSERT_TRUE(std::isfinite(v)) << "iteration " << i;
    }
    Arch arch{};
    (void)read_weights_arch(path, arch);  // must not crash either
  }
  std::printf("%d damaged files: %d refused, %d loaded (damage that left a valid file)\n",
              iterations(), refused, loaded);
  for (const auto& [kind, n] : kinds) std::printf("  %-20s %d\n", to_string(kind), n);
  // The fuzzer reached the deep checks, not only the checksums.
  EXPECT_GT(kinds[WeightsError::Kind::kWrongArchitecture], 0);
  EXPECT_GT(kinds[WeightsError::Kind::kNonFiniteValue], 0);
  EXPECT_GT(kinds[WeightsError::Kind::kTruncated], 0);
  EXPECT_GT(kinds[WeightsError::Kind::kCorruptPayload], 0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace bcnav::fw::nn
