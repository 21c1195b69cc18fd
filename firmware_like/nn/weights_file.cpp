#include "firmware_like/nn/weights_file.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

namespace bcnav::fw::nn {

namespace {

static_assert(std::endian::native == std::endian::little,
              "weights files are little-endian; add byte swapping for this target");

constexpr char kMagic[8] = {'B', 'C', 'N', 'A', 'V', 'N', 'N', '\0'};
constexpr std::uint32_t kVersion = 1;
constexpr std::uint32_t kHeaderSize = 64;

constexpr std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}
constexpr auto kCrcTable = make_crc_table();

struct Header {
  std::uint8_t bytes[kHeaderSize]{};

  template <class T>
  void put(std::size_t at, T v) {
    std::memcpy(bytes + at, &v, sizeof v);
  }
  template <class T>
  T get(std::size_t at) const {
    T v;
    std::memcpy(&v, bytes + at, sizeof v);
    return v;
  }
  std::uint32_t own_crc() const { return crc32({bytes, 60}); }
};

void write_arch(Header& h, const Arch& a) {
  h.put<std::int32_t>(16, a.in_h);
  h.put<std::int32_t>(20, a.in_w);
  h.put<std::int32_t>(24, a.in_c);
  h.put<std::int32_t>(28, a.conv1);
  h.put<std::int32_t>(32, a.conv2);
  h.put<std::int32_t>(36, a.dense);
  h.put<std::uint32_t>(40, a.dense_relu ? 1u : 0u);
  h.put<float>(44, a.dropout);
  h.put<std::int32_t>(48, a.out);
}

Arch read_arch(const Header& h) {
  Arch a{};
  a.in_h = h.get<std::int32_t>(16);
  a.in_w = h.get<std::int32_t>(20);
  a.in_c = h.get<std::int32_t>(24);
  a.conv1 = h.get<std::int32_t>(28);
  a.conv2 = h.get<std::int32_t>(32);
  a.dense = h.get<std::int32_t>(36);
  a.dense_relu = h.get<std::uint32_t>(40) != 0;
  a.dropout = h.get<float>(44);
  a.out = h.get<std::int32_t>(48);
  return a;
}

std::string describe(const Arch& a) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%dx%dx%d, conv %d, conv %d, dense %d%s, dropout %.2g, out %d",
                a.in_w, a.in_h, a.in_c, a.conv1, a.conv2, a.dense, a.dense_relu ? " relu" : "",
                static_cast<double>(a.dropout), a.out);
  return buf;
}

// The first field in which two architectures differ, as "field: file X, network Y".
std::string first_difference(const Arch& file, const Arch& net) {
  auto diff = [](const char* name, double f, double n) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "%s: file has %g, network has %g", name, f, n);
    return std::string(buf);
  };
  if (file.in_h != net.in_h) return diff("input height", file.in_h, net.in_h);
  if (file.in_w != net.in_w) return diff("input width", file.in_w, net.in_w);
  if (file.in_c != net.in_c) return diff("input channels", file.in_c, net.in_c);
  if (file.conv1 != net.conv1) return diff("conv1 filters", file.conv1, net.conv1);
  if (file.conv2 != net.conv2) return diff("conv2 filters", file.conv2, net.conv2);
  if (file.dense != net.dense) return diff("dense units", file.dense, net.dense);
  if (file.dense_relu != net.dense_relu) return diff("dense ReLU", file.dense_relu, net.dense_relu);
  if (file.dropout != net.dropout) return diff("dropout", file.dropout, net.dropout);
  return diff("outputs", file.out, net.out);
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

WeightsError error(WeightsError::Kind kind, const std::string& path, const std::string& what) {
  return WeightsError{kind, "weights file " + path + ": " + what};
}

// Reads and checks the header; returns the error or fills `header`.
std::optional<WeightsError> read_header(std::FILE* f, const std::string& path, Header& header) {
  const std::size_t got = std::fread(header.bytes, 1, kHeaderSize, f);
  if (got < sizeof kMagic || std::memcmp(header.bytes, kMagic, sizeof kMagic) != 0) {
    return error(
        WeightsError::Kind::kNotAWeightsFile, path,
        got == 0 ? "empty file, not a bcnav weights file" : "not a bcnav weights file (bad magic)");
  }
  if (got < 16) {
    return error(WeightsError::Kind::kTruncated, path,
                 "truncated inside the header (" + std::to_string(got) + " bytes)");
  }
  const auto version = header.get<std::uint32_t>(8);
  if (version != kVersion) {
    return error(WeightsError::Kind::kUnsupportedVersion, path,
                 "format version " + std::to_string(version) + ", this build reads version " +
                     std::to_string(kVersion));
  }
  if (got < kHeaderSize || header.get<std::uint32_t>(12) != kHeaderSize) {
    return error(WeightsError::Kind::kTruncated, path,
                 "truncated inside the header (" + std::to_string(got) + " of " +
                     std::to_string(kHeaderSize) + " bytes)");
  }
  if (header.own_crc() != header.get<std::uint32_t>(60)) {
    return error(WeightsError::Kind::kCorruptHeader, path, "header checksum mismatch");
  }
  return std::nullopt;
}

}  // namespace

std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc) {
  crc = ~crc;
  for (const std::uint8_t b : bytes) crc = kCrcTable[(crc ^ b) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

const char* to_string(WeightsError::Kind kind) {
  switch (kind) {
    case WeightsError::Kind::kCannotOpen:
      return "cannot open";
    case WeightsError::Kind::kNotAWeightsFile:
      return "not a weights file";
    case WeightsError::Kind::kUnsupportedVersion:
      return "unsupported version";
    case WeightsError::Kind::kCorruptHeader:
      return "corrupt header";
    case WeightsError::Kind::kWrongArchitecture:
      return "wrong architecture";
    case WeightsError::Kind::kTruncated:
      return "truncated";
    case WeightsError::Kind::kTrailingData:
      return "trailing data";
    case WeightsError::Kind::kCorruptPayload:
      return "corrupt payload";
    case WeightsError::Kind::kNonFiniteValue:
      return "non-finite value";
  }
  return "?";
}

std::optional<WeightsError> save_weights(const std::string& path, const Arch& arch,
                                         std::span<const float> params) {
  if (params.size() != ParamLayout::of(arch).total) {
    return error(WeightsError::Kind::kWrongArchitecture, path,
                 "parameter block has " + std::to_string(params.size()) + " floats, " +
                     describe(arch) + " needs " + std::to_string(ParamLayout::of(arch).total));
  }
  std::uint32_t payload_crc = 0;
  for (const auto& [name, at, n] : ParamLayout::of(arch).tensors) {
    payload_crc =
        crc32({reinterpret_cast<const std::uint8_t*>(params.data() + at), n * 4}, payload_crc);
  }
  Header h;
  std::memcpy(h.bytes, kMagic, sizeof kMagic);
  h.put<std::uint32_t>(8, kVersion);
  h.put<std::uint32_t>(12, kHeaderSize);
  write_arch(h, arch);
  h.put<std::uint32_t>(52, payload_crc);
  h.put<std::uint32_t>(56, static_cast<std::uint32_t>(parameter_count(arch)));
  h.put<std::uint32_t>(60, h.own_crc());

  const std::string tmp = path + ".tmp";
  {
    File f(std::fopen(tmp.c_str(), "wb"));
    if (!f) return error(WeightsError::Kind::kCannotOpen, tmp, "cannot be created for writing");
    bool ok = std::fwrite(h.bytes, 1, kHeaderSize, f.get()) == kHeaderSize;
    for (const auto& [name, at, n] : ParamLayout::of(arch).tensors) {
      ok = ok && std::fwrite(params.data() + at, sizeof(float), n, f.get()) == n;
    }
    ok = std::fflush(f.get()) == 0 && ok;
    if (!ok) {
      std::remove(tmp.c_str());
      return error(WeightsError::Kind::kCannotOpen, tmp, "write failed (disk full?)");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    return error(WeightsError::Kind::kCannotOpen, path, "cannot replace it with " + tmp);
  }
  return std::nullopt;
}

std::optional<WeightsError> read_weights_arch(const std::string& path, Arch& arch) {
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) return error(WeightsError::Kind::kCannotOpen, path, "cannot be opened");
  Header h;
  if (auto e = read_header(f.get(), path, h)) return e;
  arch = read_arch(h);
  return std::nullopt;
}

std::optional<WeightsError> load_weights(const std::string& path, const Arch& arch,
                                         std::span<float> params) {
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) return error(WeightsError::Kind::kCannotOpen, path, "cannot be opened");
  Header h;
  if (auto e = read_header(f.get(), path, h)) return e;
  const Arch in_file = read_arch(h);
  if (!(in_file == arch)) {
    return error(WeightsError::Kind::kWrongArchitecture, path,
                 "holds another network (" + first_difference(in_file, arch) +
                     "; file: " + describe(in_file) + ")");
  }
  if (params.size() != ParamLayout::of(arch).total) {
    return error(WeightsError::Kind::kWrongArchitecture, path,
                 "destination has " + std::to_string(params.size()) + " floats, expected " +
                     std::to_string(ParamLayout::of(arch).total));
  }
  const std::size_t count = h.get<std::uint32_t>(56);
  if (count != parameter_count(arch)) {
    return error(WeightsError::Kind::kCorruptHeader, path,
                 "header says " + std::to_string(count) + " values, the architecture has " +
                     std::to_string(parameter_count(arch)));
  }

  // First pass: size and checksum, through a fixed buffer, before anything is written.
  std::fseek(f.get(), 0, SEEK_END);
  const long end = std::ftell(f.get());
  const std::size_t expected = kHeaderSize + count * sizeof(float);
  if (end >= 0 && static_cast<std::size_t>(end) < expected) {
    return error(WeightsError::Kind::kTruncated, path,
                 "truncated: " + std::to_string(end) + " bytes, the header promises " +
                     std::to_string(expected));
  }
  if (end >= 0 && static_cast<std::size_t>(end) > expected) {
    return error(WeightsError::Kind::kTrailingData, path,
                 std::to_string(static_cast<std::size_t>(end) - expected) +
                     " bytes after the payload (" + std::to_string(expected) + " expected)");
  }
  std::fseek(f.get(), kHeaderSize, SEEK_SET);
  std::vector<std::uint8_t> buffer(std::size_t(1) << 16);
  std::uint32_t crc = 0;
  bool finite = true;
  std::size_t first_bad = 0;
  for (std::size_t done = 0; done < count * sizeof(float);) {
    const std::size_t want = std::min(buffer.size(), count * sizeof(float) - done);
    const std::size_t got = std::fread(buffer.data(), 1, want, f.get());
    if (got != want) {
      return error(WeightsError::Kind::kTruncated, path,
                   "read failed at byte " + std::to_string(kHeaderSize + done + got));
    }
    crc = crc32({buffer.data(), got}, crc);
    for (std::size_t i = 0; finite && i + 4 <= got; i += 4) {
      float v;
      std::memcpy(&v, buffer.data() + i, 4);
      if (!std::isfinite(v)) {
        finite = false;
        first_bad = (done + i) / 4;
      }
    }
    done += got;
  }
  if (crc != h.get<std::uint32_t>(52)) {
    return error(WeightsError::Kind::kCorruptPayload, path, "payload checksum mismatch");
  }
  if (!finite) {
    return error(WeightsError::Kind::kNonFiniteValue, path,
                 "value " + std::to_string(first_bad) + " is NaN or infinite");
  }

  // Second pass: into the destination.
  std::fseek(f.get(), kHeaderSize, SEEK_SET);
  for (const auto& [name, at, n] : ParamLayout::of(arch).tensors) {
    if (std::fread(params.data() + at, sizeof(float), n, f.get()) != n) {
      return error(WeightsError::Kind::kTruncated, path, "changed while being read");
    }
  }
  return std::nullopt;
}

}  // namespace bcnav::fw::nn
