// Seed recordings for fuzzing the MCAP reader (see mcap_fuzz_seeds.hpp). Small chunks (2 KiB)
// so that a seed of a few KB already has several chunks, message indexes and a full summary.
#include "tests/fuzz/mcap_fuzz_seeds.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>

#include "idl/mcap/mcap.hpp"

namespace bcnav::mcap::fuzz {

namespace {

std::vector<std::uint8_t> record(const std::string& path, Compression c, int messages) {
  {
    WriterOptions o;
    o.compression = c;
    o.chunk_bytes = 2048;
    o.profile = "bcnav";
    Writer w(path, o);
    const auto s = w.add_schema("bcnav::msg::T", "omgidl", "struct T { int32 x; };");
    const auto a = w.add_channel(s, "bcnav/a", "cdr", {{"k", "v"}});
    const auto b = w.add_channel(0, "bcnav/b", "raw");
    w.add_metadata("seed", {{"compression", std::string(name_of(c))}});
    std::vector<std::uint8_t> data;
    for (int i = 0; i < messages; ++i) {
      data.resize(static_cast<std::size_t>(i * 37 % 700));
      for (std::size_t k = 0; k < data.size(); ++k) data[k] = static_cast<std::uint8_t>(k / 3 + i);
      w.write(i % 3 == 0 ? b : a, static_cast<std::uint32_t>(i), 1000u + 10'000'000ull * i,
              10'000'000ull * i, data);
    }
  }
  std::ifstream f(path, std::ios::binary);
  std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(f), {}};
  std::filesystem::remove(path);
  return bytes;
}

}  // namespace

std::vector<std::pair<std::string, std::vector<std::uint8_t>>> seeds(
    const std::string& scratch_dir) {
  std::filesystem::create_directories(scratch_dir);
  const std::string tmp = scratch_dir + "/seed.tmp";
  std::vector<std::pair<std::string, std::vector<std::uint8_t>>> out;
  for (Compression c : {Compression::kNone, Compression::kZstd, Compression::kLz4})
    out.emplace_back(std::string(name_of(c)) + ".mcap", record(tmp, c, 40));
  out.emplace_back("single.mcap", record(tmp, Compression::kZstd, 1));
  out.emplace_back("empty_recording.mcap", record(tmp, Compression::kLz4, 0));
  // A killed writer: no summary, no footer, the last chunk cut in half.
  std::vector<std::uint8_t> killed = record(tmp, Compression::kNone, 40);
  killed.resize(killed.size() * 2 / 3);
  out.emplace_back("killed.mcap", std::move(killed));
  return out;
}

}  // namespace bcnav::mcap::fuzz
