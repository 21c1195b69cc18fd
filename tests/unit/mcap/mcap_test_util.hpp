// Helpers of the MCAP tests: file bytes in and out, a reference recording, and a walk over the
// top-level records written independently of the library's reader (so tests locate chunks and
// count their messages without trusting the code under test).
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "idl/mcap/mcap.hpp"

namespace bcnav::mcap::test {

inline std::string temp_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "bcnav_mcap_tests";
  std::filesystem::create_directories(dir);
  return (dir / (std::to_string(::getpid()) + "_" + name)).string();
}

inline std::vector<std::uint8_t> slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

inline void spit(const std::string& path, const std::vector<std::uint8_t>& b) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

inline std::uint64_t get_u64(const std::vector<std::uint8_t>& b, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | b[at + static_cast<std::size_t>(i)];
  return v;
}
inline void put_u64(std::vector<std::uint8_t>& b, std::size_t at, std::uint64_t v) {
  for (int i = 0; i < 8; ++i)
    b[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
}

struct TopRecord {
  std::uint8_t op;
  std::uint64_t offset;  // of the opcode
  std::uint64_t length;  // content length
};

// The records of the data section and summary, opcode by opcode up to the footer.
inline std::vector<TopRecord> walk(const std::vector<std::uint8_t>& b) {
  std::vector<TopRecord> out;
  std::size_t pos = 8;
  while (pos + 9 <= b.size()) {
    const TopRecord r{b[pos], pos, get_u64(b, pos + 1)};
    if (r.length > b.size() - pos - 9) break;
    out.push_back(r);
    if (r.op == 0x02) break;  // footer
    pos += 9 + r.length;
  }
  return out;
}

struct ChunkInfo {
  std::uint64_t offset, end;  // end: first byte after the chunk record
  std::uint64_t messages;     // from the MessageIndex records after it
};

inline std::vector<ChunkInfo> chunks_of(const std::vector<std::uint8_t>& b) {
  std::vector<ChunkInfo> out;
  for (const TopRecord& r : walk(b)) {
    if (r.op == 0x06) out.push_back({r.offset, r.offset + 9 + r.length, 0});
    if (r.op == 0x07 && !out.empty()) out.back().messages += (r.length - 6) / 16;
  }
  return out;
}

inline std::uint64_t offset_of(const std::vector<std::uint8_t>& b, std::uint8_t op) {
  for (const TopRecord& r : walk(b))
    if (r.op == op) return r.offset;
  return 0;
}

struct Sent {
  std::uint16_t channel;
  std::uint32_t seq;
  std::uint64_t log, pub;
  std::vector<std::uint8_t> data;
};

// A recording of three channels: `n` messages 10 ms apart, payload sizes from 0 bytes to
// 200 KB, seeded bytes. Chunks close at 256 KiB.
inline std::vector<Sent> write_reference(const std::string& path, Compression c, int n = 120,
                                         std::uint64_t chunk_bytes = 256 * 1024) {
  WriterOptions o;
  o.compression = c;
  o.chunk_bytes = chunk_bytes;
  o.profile = "bcnav";
  Writer w(path, o);
  const auto s1 = w.add_schema("bcnav::msg::A", "omgidl", "struct A { int32 x; };");
  const auto s2 = w.add_schema("bcnav::msg::B", "omgidl", "struct B { octet y[4]; };");
  const std::uint16_t ch[3] = {w.add_channel(s1, "bcnav/a", "cdr", {{"qos", "reliable"}}),
                               w.add_channel(s2, "bcnav/b", "cdr"),
                               w.add_channel(0, "bcnav/raw", "raw")};
  w.add_metadata("recording", {{"robot", "bcnav-sim"}, {"seed", "7"}});
  std::mt19937 rng(1234);
  std::vector<Sent> sent;
  const std::size_t sizes[] = {0, 1, 17, 1000, 4096, 65536, 200000};
  for (int i = 0; i < n; ++i) {
    Sent m{ch[i % 3],
           static_cast<std::uint32_t>(i / 3),
           1'000'000'000ull + 10'000'000ull * i,
           999'000'000ull + 10'000'000ull * i,
           {}};
    m.data.resize(sizes[static_cast<std::size_t>(i) % std::size(sizes)]);
    // Compressible but not constant: runs of seeded bytes.
    for (std::size_t k = 0; k < m.data.size(); ++k)
      m.data[k] = static_cast<std::uint8_t>(k % 64 == 0 ? rng() : m.data[k - 1] + 1);
    w.write(m.channel, m.seq, m.log, m.pub, m.data);
    sent.push_back(std::move(m));
  }
  w.close();
  return sent;
}

}  // namespace bcnav::mcap::test
