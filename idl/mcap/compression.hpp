// Chunk compression: zstd (libzstd) and lz4 in its FRAME format (liblz4's lz4frame), the two
// compressions MCAP names. Decompression is streaming into a buffer that grows only with the
// real output and stops at a limit, so a damaged or hostile chunk can never make the reader
// allocate more than the limit, whatever its header claims.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mcap/mcap.hpp"

namespace bcnav::mcap::detail {

// The MCAP chunk compression string: "" for none, "zstd", "lz4".
std::string_view chunk_compression_name(Compression c);

std::vector<std::uint8_t> compress(Compression c, std::span<const std::uint8_t> in);

// Decompresses `in` into `out`; false with `error` set on failure, including output longer
// than `limit` bytes.
bool decompress(Compression c, std::span<const std::uint8_t> in, std::uint64_t limit,
                std::vector<std::uint8_t>& out, std::string& error);

}  // namespace bcnav::mcap::detail
