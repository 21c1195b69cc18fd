#include "firmware_like/nn/convnet/convnet_weights.hpp"

#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <vector>

namespace bcnav::fw::nn {

namespace {

static_assert(std::endian::native == std::endian::little,
              "weights files are little-endian; add byte swapping for this target");

constexpr char kMagic[8] = {'B', 'C', 'N', 'A', 'V', 'C', 'N', '\0'};
constexpr char kPaperMagic[8] = {'B', 'C', 'N', 'A', 'V', 'N', 'N', '\0'};
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kHeader = 128;

template <class T>
void put(std::uint8_t* h, std::size_t at, T v) {
  std::memcpy(h + at, &v, sizeof v);
}
template <class T>
T get(const std::uint8_t* h, std::size_t at) {
  T v;
  std::memcpy(&v, h + at, sizeof v);
  return v;
}

WeightsError error(WeightsError::Kind kind, const std::string& path, const std::string& what) {
  return WeightsError{kind, "weights file " + path + ": " + what};
}

void write_arch(std::uint8_t* h, const ConvNetArch& a) {
  put<std::int32_t>(h, 16, a.in);
  put<std::int32_t>(h, 20, a.layers);
  for (int l = 0; l < kMaxConvLayers; ++l)
    put<std::int32_t>(h, 24 + 4 * std::size_t(l), a.channels[l]);
  put<std::int32_t>(h, 48, a.head);
  put<std::int32_t>(h, 52, a.out);
}

ConvNetArch read_arch(const std::uint8_t* h) {
  ConvNetArch a;
  a.in = get<std::int32_t>(h, 16);
  a.layers = get<std::int32_t>(h, 20);
  for (int l = 0; l < kMaxConvLayers; ++l)
    a.channels[l] = get<std::int32_t>(h, 24 + 4 * std::size_t(l));
  a.head = get<std::int32_t>(h, 48);
  a.out = get<std::int32_t>(h, 52);
  return a;
}

// An architecture read from a file is untrusted: it is checked before anything describes it
// or indexes by it (a layer count beyond kMaxConvLayers would read past the channel list).
std::optional<WeightsError> check_arch_in_file(const ConvNetArch& a, const std::string& path) {
  const std::string why = check(a);
  if (why.empty()) return std::nullopt;
  return error(WeightsError::Kind::kCorruptHeader, path,
               "the header's architecture is invalid: " + why);
}

std::string first_difference(const ConvNetArch& f, const ConvNetArch& n) {
  auto diff = [](const std::string& name, int a, int b) {
    return name + ": file has " + std::to_string(a) + ", network has " + std::to_string(b);
  };
  if (f.in != n.in) return diff("input size", f.in, n.in);
  if (f.layers != n.layers) return diff("conv layers", f.layers, n.layers);
  for (int l = 0; l < kMaxConvLayers; ++l) {
    if (f.channels[l] != n.channels[l]) {
      return diff("conv layer " + std::to_string(l + 1) + " filters", f.channels[l], n.channels[l]);
    }
  }
  if (f.head != n.head) return diff("head units", f.head, n.head);
  return diff("outputs", f.out, n.out);
}

std::optional<WeightsError> read_header(const std::vector<std::uint8_t>& bytes,
                                        const std::string& path) {
  if (bytes.size() >= 8 && std::memcmp(bytes.data(), kPaperMagic, 8) == 0) {
    return error(WeightsError::Kind::kWrongArchitecture, path,
                 "holds a paper-shaped network (--net paper, authors or small), not a ConvNet");
  }
  if (bytes.size() < 8 || std::memcmp(bytes.data(), kMagic, 8) != 0) {
    return error(WeightsError::Kind::kNotAWeightsFile, path,
                 bytes.empty() ? "empty file, not a bcnav weights file"
                               : "not a bcnav ConvNet weights file (bad magic)");
  }
  if (bytes.size() < kHeader) {
    return error(WeightsError::Kind::kTruncated, path,
                 "truncated inside the header (" + std::to_string(bytes.size()) + " of " +
                     std::to_string(kHeader) + " bytes)");
  }
  const auto version = get<std::uint32_t>(bytes.data(), 8);
  if (version != kVersion) {
    return error(WeightsError::Kind::kUnsupportedVersion, path,
                 "format version " + std::to_string(version) + ", this build reads version " +
                     std::to_string(kVersion));
  }
  if (get<std::uint32_t>(bytes.data(), 12) != kHeader ||
      crc32({bytes.data(), 124}) != get<std::uint32_t>(bytes.data(), 124)) {
    return error(WeightsError::Kind::kCorruptHeader, path, "header checksum mismatch");
  }
  return std::nullopt;
}

std::optional<WeightsError> read_file(const std::string& path, std::vector<std::uint8_t>& bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return error(WeightsError::Kind::kCannotOpen, path, "cannot be opened");
  bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return std::nullopt;
}

}  // namespace

bool is_convnet_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  return in.read(magic, 8) && std::memcmp(magic, kMagic, 8) == 0;
}

std::optional<WeightsError> save_convnet(const std::string& path, const ConvNetArch& arch,
                                         const ConvNetState& s) {
  const std::size_t floats = 4 * s.block + 4 * s.channels;
  std::vector<std::uint8_t> out(kHeader + floats * 4, 0);
  std::uint8_t* p = out.data() + kHeader;
  for (const float* block : {s.params, s.averaged, s.moment1, s.moment2}) {
    std::memcpy(p, block, s.block * 4);
    p += s.block * 4;
  }
  for (const float* block : {s.run_mean, s.run_var, s.avg_mean, s.avg_var}) {
    std::memcpy(p, block, s.channels * 4);
    p += s.channels * 4;
  }
  std::uint8_t* h = out.data();
  std::memcpy(h, kMagic, 8);
  put<std::uint32_t>(h, 8, kVersion);
  put<std::uint32_t>(h, 12, static_cast<std::uint32_t>(kHeader));
  write_arch(h, arch);
  put<std::uint64_t>(h, 56, *s.steps);
  put<std::uint32_t>(h, 64, static_cast<std::uint32_t>(s.block));
  put<std::uint32_t>(h, 68, static_cast<std::uint32_t>(s.channels));
  put<std::uint64_t>(h, 72, floats * 4);
  put<std::uint32_t>(h, 80, crc32({out.data() + kHeader, floats * 4}));
  put<std::uint32_t>(h, 124, crc32({h, 124}));

  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr)
    return error(WeightsError::Kind::kCannotOpen, tmp, "cannot be created for writing");
  bool ok = std::fwrite(out.data(), 1, out.size(), f) == out.size();
  ok = std::fflush(f) == 0 && ok;
  ok = std::fclose(f) == 0 && ok;
  if (!ok) {
    std::remove(tmp.c_str());
    return error(WeightsError::Kind::kCannotOpen, tmp, "write failed (disk full?)");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    return error(WeightsError::Kind::kCannotOpen, path, "cannot replace it with " + tmp);
  }
  return std::nullopt;
}

std::optional<WeightsError> read_convnet_arch(const std::string& path, ConvNetArch& arch) {
  std::vector<std::uint8_t> bytes;
  if (auto e = read_file(path, bytes)) return e;
  if (auto e = read_header(bytes, path)) return e;
  const ConvNetArch in_file = read_arch(bytes.data());
  if (auto e = check_arch_in_file(in_file, path)) return e;
  arch = in_file;
  return std::nullopt;
}

std::optional<WeightsError> load_convnet(const std::string& path, const ConvNetArch& arch,
                                         const ConvNetState& s) {
  std::vector<std::uint8_t> bytes;
  if (auto e = read_file(path, bytes)) return e;
  if (auto e = read_header(bytes, path)) return e;
  const std::uint8_t* h = bytes.data();
  const ConvNetArch in_file = read_arch(h);
  if (auto e = check_arch_in_file(in_file, path)) return e;
  if (!(in_file == arch)) {
    return error(WeightsError::Kind::kWrongArchitecture, path,
                 "holds another network (" + first_difference(in_file, arch) +
                     "; file: " + describe(in_file) + ")");
  }
  if (get<std::uint32_t>(h, 64) != s.block || get<std::uint32_t>(h, 68) != s.channels) {
    return error(WeightsError::Kind::kCorruptHeader, path,
                 "block sizes do not match the architecture");
  }
  const std::size_t floats = 4 * s.block + 4 * s.channels;
  const std::size_t expected = kHeader + floats * 4;
  if (get<std::uint64_t>(h, 72) != floats * 4) {
    return error(WeightsError::Kind::kCorruptHeader, path,
                 "payload size does not match the architecture");
  }
  if (bytes.size() < expected) {
    return error(WeightsError::Kind::kTruncated, path,
                 "truncated: " + std::to_string(bytes.size()) + " bytes, the header promises " +
                     std::to_string(expected));
  }
  if (bytes.size() > expected) {
    return error(WeightsError::Kind::kTrailingData, path,
                 std::to_string(bytes.size() - expected) + " bytes after the payload");
  }
  if (crc32({h + kHeader, floats * 4}) != get<std::uint32_t>(h, 80)) {
    return error(WeightsError::Kind::kCorruptPayload, path, "payload checksum mismatch");
  }
  for (std::size_t i = 0; i < floats; ++i) {
    const float v = get<float>(h, kHeader + 4 * i);
    if (!std::isfinite(v)) {
      return error(WeightsError::Kind::kNonFiniteValue, path,
                   "value " + std::to_string(i) + " is NaN or infinite");
    }
  }
  const std::uint8_t* p = h + kHeader;
  for (float* block : {s.params, s.averaged, s.moment1, s.moment2}) {
    std::memcpy(block, p, s.block * 4);
    p += s.block * 4;
  }
  for (float* block : {s.run_mean, s.run_var, s.avg_mean, s.avg_var}) {
    std::memcpy(block, p, s.channels * 4);
    p += s.channels * 4;
  }
  *s.steps = get<std::uint64_t>(h, 56);
  return std::nullopt;
}

}  // namespace bcnav::fw::nn
