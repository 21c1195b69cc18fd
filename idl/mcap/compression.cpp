// zstd and lz4-frame compression of MCAP chunks.
#include "mcap/compression.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <algorithm>
#include <memory>
#include <stdexcept>

namespace bcnav::mcap::detail {

namespace {

// Recorder chunks are written on the recording path: fast levels. zstd 3 is its default and
// compresses ~300 MB/s on one core; lz4 default frame settings.
constexpr int kZstdLevel = 3;

std::vector<std::uint8_t> zstd_compress(std::span<const std::uint8_t> in) {
  std::vector<std::uint8_t> out(ZSTD_compressBound(in.size()));
  const std::size_t n = ZSTD_compress(out.data(), out.size(), in.data(), in.size(), kZstdLevel);
  if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n));
  out.resize(n);
  return out;
}

std::vector<std::uint8_t> lz4_compress(std::span<const std::uint8_t> in) {
  LZ4F_preferences_t prefs{};
  prefs.frameInfo.contentSize = in.size();  // lets readers size their buffer
  std::vector<std::uint8_t> out(LZ4F_compressFrameBound(in.size(), &prefs));
  const std::size_t n = LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), &prefs);
  if (LZ4F_isError(n)) throw std::runtime_error(std::string("lz4: ") + LZ4F_getErrorName(n));
  out.resize(n);
  return out;
}

// Grows `out` by at most `step` without passing limit + 1 (one byte over tells "too long").
bool grow(std::vector<std::uint8_t>& out, std::size_t& used, std::uint64_t limit) {
  if (used < out.size()) return true;
  if (out.size() > limit) return false;
  const std::size_t step = std::max<std::size_t>(out.size(), 64 * 1024);
  out.resize(static_cast<std::size_t>(std::min<std::uint64_t>(out.size() + step, limit + 1)));
  return true;
}

bool zstd_decompress(std::span<const std::uint8_t> in, std::uint64_t limit,
                     std::vector<std::uint8_t>& out, std::string& error) {
  std::unique_ptr<ZSTD_DCtx, decltype(&ZSTD_freeDCtx)> ctx(ZSTD_createDCtx(), ZSTD_freeDCtx);
  if (!ctx) {
    error = "zstd: cannot create a decompression context";
    return false;
  }
  // Window sizes beyond 128 MiB would let a crafted frame demand that much memory.
  ZSTD_DCtx_setParameter(ctx.get(), ZSTD_d_windowLogMax, 27);
  ZSTD_inBuffer src{in.data(), in.size(), 0};
  std::size_t used = 0;
  out.clear();
  std::size_t last = 1;
  while (true) {
    if (!grow(out, used, limit)) {
      error = "zstd: decompressed data longer than " + std::to_string(limit) + " bytes";
      return false;
    }
    ZSTD_outBuffer dst{out.data(), out.size(), used};
    last = ZSTD_decompressStream(ctx.get(), &dst, &src);
    used = dst.pos;
    if (ZSTD_isError(last)) {
      error = std::string("zstd: ") + ZSTD_getErrorName(last);
      return false;
    }
    if (used > limit) {
      error = "zstd: decompressed data longer than " + std::to_string(limit) + " bytes";
      return false;
    }
    if (last == 0 && src.pos == src.size) break;  // frame(s) done, input consumed
    if (src.pos == src.size && used < out.size()) {
      error = "zstd: compressed data ends inside a frame";
      return false;
    }
  }
  out.resize(used);
  return true;
}

bool lz4_decompress(std::span<const std::uint8_t> in, std::uint64_t limit,
                    std::vector<std::uint8_t>& out, std::string& error) {
  LZ4F_dctx* raw = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION))) {
    error = "lz4: cannot create a decompression context";
    return false;
  }
  std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> ctx(
      raw, LZ4F_freeDecompressionContext);
  std::size_t src_pos = 0;
  std::size_t used = 0;
  std::size_t hint = 1;
  out.clear();
  while (src_pos < in.size()) {
    if (!grow(out, used, limit)) {
      error = "lz4: decompressed data longer than " + std::to_string(limit) + " bytes";
      return false;
    }
    std::size_t dst_n = out.size() - used;
    std::size_t src_n = in.size() - src_pos;
    hint = LZ4F_decompress(ctx.get(), out.data() + used, &dst_n, in.data() + src_pos, &src_n,
                           nullptr);
    if (LZ4F_isError(hint)) {
      error = std::string("lz4: ") + LZ4F_getErrorName(hint);
      return false;
    }
    used += dst_n;
    src_pos += src_n;
    if (used > limit) {
      error = "lz4: decompressed data longer than " + std::to_string(limit) + " bytes";
      return false;
    }
    if (src_n == 0 && dst_n == 0 && used < out.size()) {
      error = "lz4: decompression makes no progress";
      return false;
    }
  }
  // hint == 0: the last frame is complete. Otherwise the input stopped inside a frame - but
  // LZ4F may still hold output it could not write into a full buffer: drain it.
  while (hint != 0) {
    if (!grow(out, used, limit)) {
      error = "lz4: decompressed data longer than " + std::to_string(limit) + " bytes";
      return false;
    }
    std::size_t dst_n = out.size() - used;
    std::size_t src_n = 0;
    const std::uint8_t none = 0;
    hint = LZ4F_decompress(ctx.get(), out.data() + used, &dst_n, &none, &src_n, nullptr);
    if (LZ4F_isError(hint)) {
      error = std::string("lz4: ") + LZ4F_getErrorName(hint);
      return false;
    }
    used += dst_n;
    if (dst_n == 0 && hint != 0) {
      error = "lz4: compressed data ends inside a frame";
      return false;
    }
  }
  if (used > limit) {
    error = "lz4: decompressed data longer than " + std::to_string(limit) + " bytes";
    return false;
  }
  out.resize(used);
  return true;
}

}  // namespace

std::string_view chunk_compression_name(Compression c) {
  return c == Compression::kNone ? std::string_view{} : name_of(c);
}

std::vector<std::uint8_t> compress(Compression c, std::span<const std::uint8_t> in) {
  switch (c) {
    case Compression::kZstd:
      return zstd_compress(in);
    case Compression::kLz4:
      return lz4_compress(in);
    case Compression::kNone:
      break;
  }
  return {in.begin(), in.end()};
}

bool decompress(Compression c, std::span<const std::uint8_t> in, std::uint64_t limit,
                std::vector<std::uint8_t>& out, std::string& error) {
  switch (c) {
    case Compression::kZstd:
      return zstd_decompress(in, limit, out, error);
    case Compression::kLz4:
      return lz4_decompress(in, limit, out, error);
    case Compression::kNone:
      break;
  }
  if (in.size() > limit) {
    error = "chunk longer than " + std::to_string(limit) + " bytes";
    return false;
  }
  out.assign(in.begin(), in.end());
  return true;
}

}  // namespace bcnav::mcap::detail
