// Chunk compression: zstd (libzstd) and lz4 in its FRAME format (liblz4's lz4frame), the two
// compressions MCAP names. Decompression is streaming into a buffer that stops at a limit, so
// a damaged or hostile chunk can never make the reader allocate more than the limit, whatever
// its header claims. The buffer is sized by the declared size at once only up to 4 MiB (it is
// not zeroed, so pages the real output does not reach are never touched); beyond, it grows
// only with the real output.
//
// The library contexts live as long as the writer or reader that owns them. Made per chunk,
// they allocated zstd's tables and buffers and lz4's decompression buffers afresh for every
// chunk, blocks large enough that glibc hands them back to the kernel when freed: every chunk
// faulted them in again.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "idl/mcap/mcap.hpp"
#include "idl/mcap/records.hpp"

struct ZSTD_CCtx_s;
struct ZSTD_DCtx_s;
struct LZ4F_dctx_s;

namespace bcnav::mcap::detail {

// The MCAP chunk compression string: "" for none, "zstd", "lz4".
std::string_view chunk_compression_name(Compression c);

// One writer's compression. Output bytes are exactly what one-shot ZSTD_compress and
// LZ4F_compressFrame produce: reusing the zstd context does not change them.
class Compressor {
 public:
  Compressor();
  ~Compressor();
  Compressor(const Compressor&) = delete;
  Compressor& operator=(const Compressor&) = delete;

  // The most compress() writes for `n` input bytes.
  static std::size_t bound(Compression c, std::size_t n);
  // Compresses `in` into `out`, which holds at least bound(c, in.size()) bytes; returns the
  // bytes written. kNone copies. Throws std::runtime_error if the library fails.
  std::size_t compress(Compression c, std::span<const std::uint8_t> in,
                       std::span<std::uint8_t> out);

 private:
  struct FreeZstd {
    void operator()(ZSTD_CCtx_s* ctx) const;
  };
  std::unique_ptr<ZSTD_CCtx_s, FreeZstd> zstd_;  // made on first use
};

// One reader's decompression.
class Decompressor {
 public:
  Decompressor();
  ~Decompressor();
  Decompressor(const Decompressor&) = delete;
  Decompressor& operator=(const Decompressor&) = delete;

  // Decompresses `in` into `out` (its capacity is reused); false with `error` set on
  // failure, including output longer than `limit` bytes.
  bool decompress(Compression c, std::span<const std::uint8_t> in, std::uint64_t limit, Bytes& out,
                  std::string& error);

 private:
  bool zstd(std::span<const std::uint8_t> in, std::uint64_t limit, Bytes& out, std::string& error);
  bool lz4(std::span<const std::uint8_t> in, std::uint64_t limit, Bytes& out, std::string& error);

  struct FreeZstd {
    void operator()(ZSTD_DCtx_s* ctx) const;
  };
  struct FreeLz4 {
    void operator()(LZ4F_dctx_s* ctx) const;
  };
  std::unique_ptr<ZSTD_DCtx_s, FreeZstd> zstd_;  // made on first use, reset for every chunk
  std::unique_ptr<LZ4F_dctx_s, FreeLz4> lz4_;
};

}  // namespace bcnav::mcap::detail
