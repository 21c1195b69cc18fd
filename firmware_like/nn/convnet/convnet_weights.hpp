// The ConvNet's weights file: its whole training state, so that a chain of runs (one process
// per world and cycle) continues where the last one stopped and a test run infers with exactly
// what training left.
//
//   offset  size  field (little-endian)
//   0       8     magic "BCNAVCN\0"
//   8       4     format version (1)
//   12      4     header size (128)
//   16      40    architecture: in, layers, channels[6], head, out (i32 each)
//   56      8     optimizer steps taken (u64)
//   64      4     floats per parameter block (the padded ConvNetLayout total)
//   68      4     normalization channels (all layers)
//   72      8     payload bytes
//   80      4     CRC-32 of the payload
//   84      40    zero
//   124     4     CRC-32 of header bytes 0..123
//   128     ...   float32 blocks: weights, averaged weights, first moments, second moments
//                 (each `floats per block`); running means and variances of the trained
//                 weights, then of the averaged weights (each `normalization channels`)
//
// Loading checks, in order, and names the failed check: the file opens; the magic (a file of
// the paper's network gets its own message); the version; the header checksum; the
// architecture (the first field that differs); the size; the payload checksum; every value
// finite. Nothing is written into the network unless all passed. Errors are WeightsError, as for
// the paper's weights files (weights_file.hpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "firmware_like/nn/convnet/convnet_arch.hpp"
#include "firmware_like/nn/weights_file.hpp"

namespace bcnav::fw::nn {

// Where a network keeps the state the file holds.
struct ConvNetState {
  float* params;
  float* averaged;
  float* moment1;
  float* moment2;
  float* run_mean;
  float* run_var;
  float* avg_mean;
  float* avg_var;
  std::size_t block;     // floats in each of the first four
  std::size_t channels;  // floats in each of the last four
  std::uint64_t* steps;
};

std::optional<WeightsError> save_convnet(const std::string& path, const ConvNetArch& arch,
                                         const ConvNetState& state);
std::optional<WeightsError> load_convnet(const std::string& path, const ConvNetArch& arch,
                                         const ConvNetState& state);
// The architecture a ConvNet weights file holds (magic, version and header checksum checked).
std::optional<WeightsError> read_convnet_arch(const std::string& path, ConvNetArch& arch);
// true when the file starts with the ConvNet magic (for tools that take either kind).
bool is_convnet_file(const std::string& path);

}  // namespace bcnav::fw::nn
