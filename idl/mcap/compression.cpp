// zstd and lz4-frame compression of MCAP chunks.
#include "idl/mcap/compression.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace bcnav::mcap::detail {

namespace {

// Recorder chunks are written on the recording path: fast levels. zstd 3 is its default and
// compresses ~300 MB/s on one core; lz4 default frame settings.
constexpr int kZstdLevel = 3;

LZ4F_preferences_t lz4_preferences(std::size_t n) {
  LZ4F_preferences_t prefs{};
  prefs.frameInfo.contentSize = n;  // lets readers size their buffer
  return prefs;
}

// Chunks that declare at most this much are decompressed into a buffer of their declared size
// at once: one pass, and zstd needs no window buffer of its own. It is not zeroed, so if the
// data is shorter, the pages it does not reach are never touched. Larger declared sizes are
// not taken at their word: the buffer grows with the real output.
constexpr std::uint64_t kSizedAtOnce = 4u << 20;

// Makes room past `used` in `out`: first whatever capacity the buffer kept from earlier
// chunks (already allocated, so it costs no memory), then doubling the size, never past
// limit + 1 (one byte over tells "too long").
bool grow(Bytes& out, std::size_t used, std::uint64_t limit) {
  if (used < out.size()) return true;
  if (out.size() > limit) return false;
  const std::size_t step = std::max<std::size_t>(out.size(), 64 * 1024);
  std::uint64_t want = std::max<std::uint64_t>(out.size() + step, out.capacity());
  if (limit < kSizedAtOnce) want = std::max(want, limit + 1);
  out.resize(static_cast<std::size_t>(std::min<std::uint64_t>(want, limit + 1)));
  return true;
}

}  // namespace

std::string_view chunk_compression_name(Compression c) {
  return c == Compression::kNone ? std::string_view{} : name_of(c);
}

// ---- compression ----

void Compressor::FreeZstd::operator()(ZSTD_CCtx_s* ctx) const {
  ZSTD_freeCCtx(ctx);
}

Compressor::Compressor() = default;
Compressor::~Compressor() = default;

std::size_t Compressor::bound(Compression c, std::size_t n) {
  switch (c) {
    case Compression::kZstd:
      return ZSTD_compressBound(n);
    case Compression::kLz4: {
      const LZ4F_preferences_t prefs = lz4_preferences(n);
      return LZ4F_compressFrameBound(n, &prefs);
    }
    case Compression::kNone:
      break;
  }
  return n;
}

std::size_t Compressor::compress(Compression c, std::span<const std::uint8_t> in,
                                 std::span<std::uint8_t> out) {
  switch (c) {
    case Compression::kZstd: {
      if (!zstd_) {
        zstd_.reset(ZSTD_createCCtx());
        if (!zstd_) throw std::runtime_error("zstd: cannot create a compression context");
      }
      // ZSTD_compressCCtx is ZSTD_compress on a context of our own: it applies the level and
      // nothing else, so the frame is the same as from a fresh context.
      const std::size_t n =
          ZSTD_compressCCtx(zstd_.get(), out.data(), out.size(), in.data(), in.size(), kZstdLevel);
      if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n));
      return n;
    }
    case Compression::kLz4: {
      // LZ4F_compressFrame builds its context on its own stack: nothing is allocated per
      // chunk, and a kept LZ4F_cctx (LZ4F_compressFrame_usingCDict) was no faster on 1 MiB
      // chunks of camera frames.
      const LZ4F_preferences_t prefs = lz4_preferences(in.size());
      const std::size_t n =
          LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), &prefs);
      if (LZ4F_isError(n)) throw std::runtime_error(std::string("lz4: ") + LZ4F_getErrorName(n));
      return n;
    }
    case Compression::kNone:
      break;
  }
  if (out.size() < in.size()) throw std::logic_error("mcap: compress: output too small");
  if (!in.empty()) std::memcpy(out.data(), in.data(), in.size());
  return in.size();
}

// ---- decompression ----

void Decompressor::FreeZstd::operator()(ZSTD_DCtx_s* ctx) const {
  ZSTD_freeDCtx(ctx);
}
void Decompressor::FreeLz4::operator()(LZ4F_dctx_s* ctx) const {
  LZ4F_freeDecompressionContext(ctx);
}

Decompressor::Decompressor() = default;
Decompressor::~Decompressor() = default;

bool Decompressor::decompress(Compression c, std::span<const std::uint8_t> in, std::uint64_t limit,
                              Bytes& out, std::string& error) {
  switch (c) {
    case Compression::kZstd:
      return zstd(in, limit, out, error);
    case Compression::kLz4:
      return lz4(in, limit, out, error);
    case Compression::kNone:
      break;
  }
  if (in.size() > limit) {
    error = "chunk longer than " + std::to_string(limit) + " bytes";
    return false;
  }
  out.clear();
  out.append(in);
  return true;
}

bool Decompressor::zstd(std::span<const std::uint8_t> in, std::uint64_t limit, Bytes& out,
                        std::string& error) {
  if (!zstd_) {
    zstd_.reset(ZSTD_createDCtx());
    if (!zstd_) {
      error = "zstd: cannot create a decompression context";
      return false;
    }
    // Window sizes beyond 128 MiB would let a crafted frame demand that much memory. A
    // session reset keeps the parameter.
    ZSTD_DCtx_setParameter(zstd_.get(), ZSTD_d_windowLogMax, 27);
  }
  // Whatever the last chunk left (an error mid-frame included) is discarded.
  ZSTD_DCtx_reset(zstd_.get(), ZSTD_reset_session_only);
  ZSTD_DCtx* ctx = zstd_.get();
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
    last = ZSTD_decompressStream(ctx, &dst, &src);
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

bool Decompressor::lz4(std::span<const std::uint8_t> in, std::uint64_t limit, Bytes& out,
                       std::string& error) {
  if (!lz4_) {
    LZ4F_dctx* raw = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION))) {
      error = "lz4: cannot create a decompression context";
      return false;
    }
    lz4_.reset(raw);
  } else {
    // After an error the context is not resumable; after success this is a no-op.
    LZ4F_resetDecompressionContext(lz4_.get());
  }
  LZ4F_dctx* ctx = lz4_.get();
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
    hint = LZ4F_decompress(ctx, out.data() + used, &dst_n, in.data() + src_pos, &src_n, nullptr);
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
    hint = LZ4F_decompress(ctx, out.data() + used, &dst_n, &none, &src_n, nullptr);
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

}  // namespace bcnav::mcap::detail
