// The ConvNet's weights file: a round trip keeps the whole training state (a reloaded network
// infers and trains on exactly as the saved one would), and every kind of bad file is refused
// with its own message while the network stays as it was.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <vector>

#include "firmware_like/nn/convnet/convnet_weights.hpp"
#include "firmware_like/nn/network.hpp"
#include "firmware_like/nn/weights_file.hpp"
#include "tests/unit/nn/convnet/convnet_test_util.hpp"

namespace bcnav::fw::nn {
namespace {

namespace fs = std::filesystem;

std::string temp_path(const std::string& name) {
  return (fs::temp_directory_path() / ("bcnav_convnet_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::vector<char> read(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void write(const std::string& p, const std::vector<char>& b) {
  std::ofstream(p, std::ios::binary).write(b.data(), static_cast<std::streamsize>(b.size()));
}

struct Trained {
  ConvNetOptions o;
  ConvNet net;
  std::mt19937 gen{9};
  Trained() : o(options()), net(test::tiny_arch(), o) {
    std::vector<std::uint8_t> rgb;
    std::vector<float> target;
    for (int i = 0; i < 10; ++i) {
      test::batch_of(16, 4, gen, rgb, target);
      net.train_batch(rgb, target, 4);
    }
  }
  static ConvNetOptions options() {
    ConvNetOptions o;
    o.batch = 4;
    o.optimizer.ema = 0.9f;
    return o;
  }
};

TEST(ConvNetWeights, RoundTripKeepsTheTrainingState) {
  Trained t;
  const std::string p = temp_path("round.bcnw");
  ASSERT_FALSE(t.net.save(p).has_value());
  ConvNet loaded(test::tiny_arch(), t.o);
  ASSERT_FALSE(loaded.load(p).has_value());
  EXPECT_EQ(loaded.train_steps(), t.net.train_steps());
  std::vector<std::uint8_t> rgb;
  std::vector<float> target;
  test::batch_of(16, 4, t.gen, rgb, target);
  std::vector<float> a(3), b(3);
  t.net.forward(std::span(rgb).first(768), a);
  loaded.forward(std::span(rgb).first(768), b);
  EXPECT_EQ(a, b);
  // Both continue identically: the optimizer's moments and step count came along.
  EXPECT_EQ(t.net.train_batch(rgb, target, 4), loaded.train_batch(rgb, target, 4));
  EXPECT_TRUE(std::equal(t.net.params().begin(), t.net.params().end(), loaded.params().begin()));
  fs::remove(p);
}

void expect_refused(const std::string& path, WeightsError::Kind kind, const std::string& words) {
  Trained fresh;
  const std::vector<float> before(fresh.net.params().begin(), fresh.net.params().end());
  const auto e = fresh.net.load(path);
  ASSERT_TRUE(e.has_value()) << words;
  EXPECT_EQ(e->kind, kind) << e->message;
  EXPECT_NE(e->message.find(words), std::string::npos) << e->message;
  EXPECT_NE(e->message.find(path), std::string::npos) << e->message;
  EXPECT_TRUE(std::equal(before.begin(), before.end(), fresh.net.params().begin()));
}

TEST(ConvNetWeights, EveryKindOfBadFileIsRefused) {
  Trained t;
  const std::string good = temp_path("good.bcnw"), bad = temp_path("bad.bcnw");
  ASSERT_FALSE(t.net.save(good).has_value());
  const std::vector<char> bytes = read(good);

  expect_refused(temp_path("missing.bcnw"), WeightsError::Kind::kCannotOpen, "cannot be opened");
  write(bad, {});
  expect_refused(bad, WeightsError::Kind::kNotAWeightsFile, "empty file");
  write(bad, std::vector<char>(200, 'x'));
  expect_refused(bad, WeightsError::Kind::kNotAWeightsFile, "bad magic");
  write(bad, std::vector<char>(bytes.begin(), bytes.begin() + 60));
  expect_refused(bad, WeightsError::Kind::kTruncated, "inside the header");
  auto v = bytes;
  v[8] = 7;
  write(bad, v);
  expect_refused(bad, WeightsError::Kind::kUnsupportedVersion, "format version 7");
  v = bytes;
  v[58] ^= 1;  // the step count, covered by the header checksum
  write(bad, v);
  expect_refused(bad, WeightsError::Kind::kCorruptHeader, "header checksum");
  write(bad, std::vector<char>(bytes.begin(), bytes.end() - 8));
  expect_refused(bad, WeightsError::Kind::kTruncated, "truncated");
  v = bytes;
  v.push_back(0);
  write(bad, v);
  expect_refused(bad, WeightsError::Kind::kTrailingData, "after the payload");
  v = bytes;
  v[400] ^= 0x20;
  write(bad, v);
  expect_refused(bad, WeightsError::Kind::kCorruptPayload, "payload checksum");

  // A header whose checksum holds but whose architecture cannot exist (eight conv layers, one
  // more than the channel list has): refused before anything reads by that count.
  v = bytes;
  const std::int32_t layers = kMaxConvLayers + 2;
  std::memcpy(v.data() + 20, &layers, 4);
  const std::uint32_t crc = crc32({reinterpret_cast<const std::uint8_t*>(v.data()), 124});
  std::memcpy(v.data() + 124, &crc, 4);
  write(bad, v);
  expect_refused(bad, WeightsError::Kind::kCorruptHeader, "architecture is invalid: conv layers");
  ConvNetArch read_back;
  EXPECT_TRUE(read_convnet_arch(bad, read_back).has_value());

  // Another shape names the field that differs.
  ConvNetArch other = test::tiny_arch();
  other.head = 16;
  ConvNet wide(other, Trained::options());
  ASSERT_FALSE(wide.save(bad).has_value());
  expect_refused(bad, WeightsError::Kind::kWrongArchitecture, "head units: file has 16");

  // A file of the paper's network.
  Network<small_arch(8)> paper;
  ASSERT_FALSE(paper.save(bad).has_value());
  expect_refused(bad, WeightsError::Kind::kWrongArchitecture, "paper-shaped network");
  fs::remove(good);
  fs::remove(bad);
}

}  // namespace
}  // namespace bcnav::fw::nn
