// Weights files: a round trip, and one test per kind of bad file; a failed load leaves the
// network as it was.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "tests/unit/nn/network/tiny_nets.hpp"

namespace bcnav::fw::nn {
namespace {

using test::kTiny;
using test::kTinyAuthors;
using Kind = WeightsError::Kind;

class WeightsFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("bcnav_weights_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
    path_ = (dir_ / "net.bcw").string();
    net_.train(test::random_image(kTiny, 1), test::random_target(kTiny, 2));
    ASSERT_FALSE(net_.save(path_).has_value());
    bytes_ = read(path_);
    ASSERT_EQ(bytes_.size(), 64 + parameter_count(kTiny) * 4);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  static std::vector<char> read(const std::string& p) {
    std::ifstream f(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), {}};
  }
  void write(const std::vector<char>& b) {
    std::ofstream f(path_, std::ios::binary | std::ios::trunc);
    f.write(b.data(), static_cast<std::streamsize>(b.size()));
  }
  // Loads path_ into a fresh network and checks the error kind and that nothing changed.
  void expect_refused(Kind kind, const std::string& words) {
    Network<kTiny> other(NetworkOptions{.seed = 77});
    const std::vector<float> before(other.params().begin(), other.params().end());
    const auto e = other.load(path_);
    ASSERT_TRUE(e.has_value()) << "a bad file was accepted";
    EXPECT_EQ(e->kind, kind) << e->message;
    EXPECT_NE(e->message.find(words), std::string::npos) << e->message;
    EXPECT_NE(e->message.find(path_), std::string::npos)
        << "message names the file: " << e->message;
    EXPECT_EQ(before, std::vector<float>(other.params().begin(), other.params().end()));
  }

  std::filesystem::path dir_;
  std::string path_;
  Network<kTiny> net_{NetworkOptions{}};
  std::vector<char> bytes_;
};

TEST_F(WeightsFile, RoundTripGivesTheSameNetwork) {
  Network<kTiny> other(NetworkOptions{.seed = 77});
  ASSERT_FALSE(other.load(path_).has_value());
  EXPECT_TRUE(std::equal(net_.params().begin(), net_.params().end(), other.params().begin()));
  const auto img = test::random_image(kTiny, 9);
  std::vector<float> a(4), b(4);
  net_.forward(img, a);
  other.forward(img, b);
  EXPECT_EQ(a, b);
  for (float v : other.momentum()) ASSERT_EQ(v, 0.0f);
  Arch arch{};
  ASSERT_FALSE(read_weights_arch(path_, arch).has_value());
  EXPECT_TRUE(arch == kTiny);
}

TEST_F(WeightsFile, MissingFile) {
  std::filesystem::remove(path_);
  expect_refused(Kind::kCannotOpen, "cannot be opened");
}

TEST_F(WeightsFile, EmptyFile) {
  write({});
  expect_refused(Kind::kNotAWeightsFile, "empty");
}

TEST_F(WeightsFile, NotAWeightsFile) {
  write(std::vector<char>(500, 'x'));
  expect_refused(Kind::kNotAWeightsFile, "bad magic");
}

TEST_F(WeightsFile, UnsupportedVersion) {
  bytes_[8] = 9;
  write(bytes_);
  expect_refused(Kind::kUnsupportedVersion, "version 9");
}

TEST_F(WeightsFile, TruncatedHeader) {
  write(std::vector<char>(bytes_.begin(), bytes_.begin() + 40));
  expect_refused(Kind::kTruncated, "header");
}

TEST_F(WeightsFile, CorruptHeader) {
  bytes_[20] ^= 0x01;  // input width, without fixing the header checksum
  write(bytes_);
  expect_refused(Kind::kCorruptHeader, "header checksum");
}

TEST_F(WeightsFile, WrongArchitectureNamesTheField) {
  Network<kTinyAuthors> other_arch(NetworkOptions{});
  ASSERT_FALSE(other_arch.save(path_).has_value());
  expect_refused(Kind::kWrongArchitecture, "input height: file has 16, network has 12");
}

TEST_F(WeightsFile, TruncatedPayload) {
  write(std::vector<char>(bytes_.begin(), bytes_.end() - 10));
  expect_refused(Kind::kTruncated, "truncated");
}

TEST_F(WeightsFile, TrailingData) {
  bytes_.push_back(0);
  write(bytes_);
  expect_refused(Kind::kTrailingData, "1 bytes after the payload");
}

TEST_F(WeightsFile, CorruptPayload) {
  bytes_[64 + 1000] ^= 0x10;
  write(bytes_);
  expect_refused(Kind::kCorruptPayload, "payload checksum");
}

TEST_F(WeightsFile, NonFiniteValue) {
  net_.params()[ParamLayout::of(kTiny).conv2_b + 3] = NAN;  // a bug upstream, saved faithfully
  ASSERT_FALSE(net_.save(path_).has_value());
  expect_refused(Kind::kNonFiniteValue, "NaN or infinite");
}

TEST_F(WeightsFile, SaveToAnUnwritablePlaceSaysSo) {
  const auto e = net_.save((dir_ / "no_such_dir" / "x.bcw").string());
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->kind, Kind::kCannotOpen);
  EXPECT_TRUE(std::filesystem::exists(path_));  // the existing file is untouched
}

TEST(Crc32, KnownValue) {
  const char* s = "123456789";
  EXPECT_EQ(crc32({reinterpret_cast<const std::uint8_t*>(s), 9}), 0xCBF43926u);
}

}  // namespace
}  // namespace bcnav::fw::nn
