// The weights file: a versioned binary with the architecture in its header and CRC-32
// checksums of header and payload.
//
//   offset  size  field
//   0       8     magic "BCNAVNN\0"
//   8       4     format version (1), little-endian u32 like every field
//   12      4     header size in bytes (64 for version 1)
//   16      36    architecture: in_h, in_w, in_c, conv1, conv2, dense (i32 each),
//                 dense_relu (u32 0/1), dropout (f32), out (i32)
//   52      4     CRC-32 of the payload
//   56      4     number of float values in the payload (parameter_count(arch))
//   60      4     CRC-32 of header bytes 0..59
//   64      ...   payload: the tensors in ParamLayout order, each packed without padding,
//                 little-endian IEEE-754 float32
//
// Loading checks, in this order, and says which failed: the file opens; the magic; the
// version; the header checksum; the architecture (naming the first field that differs); the
// size (a truncated file or trailing bytes); the payload checksum; every value finite. The
// destination is written only after all of these passed (a first pass reads the file through
// a fixed buffer), so a bad file never leaves a network half loaded.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "firmware_like/nn/arch.hpp"

namespace bcnav::fw::nn {

struct WeightsError {
  enum class Kind {
    kCannotOpen,          // missing, unreadable, or cannot be written
    kNotAWeightsFile,     // wrong magic
    kUnsupportedVersion,  // a format version this build does not read
    kCorruptHeader,       // header checksum mismatch
    kWrongArchitecture,   // a valid file of another network
    kTruncated,           // shorter than its header says
    kTrailingData,        // longer than its header says
    kCorruptPayload,      // payload checksum mismatch
    kNonFiniteValue,      // checksum fine but a weight is NaN or Inf (written so by a bug)
  };
  Kind kind;
  std::string message;  // names the file and what was wrong
};

const char* to_string(WeightsError::Kind kind);

// Writes the weights of `arch` from `params` (ParamLayout::of(arch).total floats, padded
// layout). Writes to PATH.tmp and renames, so an interrupted save keeps the old file.
std::optional<WeightsError> save_weights(const std::string& path, const Arch& arch,
                                         std::span<const float> params);

// Reads a file written by save_weights into `params` (padded layout, as above) if it holds
// exactly the architecture `arch`; on any error `params` is left unchanged.
std::optional<WeightsError> load_weights(const std::string& path, const Arch& arch,
                                         std::span<float> params);

// The architecture a weights file holds (checks magic, version, header checksum).
std::optional<WeightsError> read_weights_arch(const std::string& path, Arch& arch);

// CRC-32 (IEEE 802.3, as zlib), for callers that checksum other records the same way.
std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc = 0);

}  // namespace bcnav::fw::nn
