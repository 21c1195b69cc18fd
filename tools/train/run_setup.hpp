// What a training and an evaluation both start from: the recordings behind the INPUTs turned
// into samples at the network's input size, and the network the options describe. Kept in one
// place so eval builds its samples exactly as training did.
#pragma once

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "firmware_like/nn/model.hpp"
#include "tools/train/command_options.hpp"
#include "tools/train/inputs.hpp"
#include "tools/train/recording_samples.hpp"
#include "tools/train/sample_set.hpp"

namespace bcnav::tools::train {

struct LoadedSamples {
  SampleSet set;
  std::vector<RecordingInput> inputs;
  std::vector<RecordingStats> recordings;  // one per input, same order
};

// The input side of the network `o` describes (conv: --net-input; paper/authors 256, small 128).
int network_input_side(const CommandOptions& o);

// Resolves the INPUTs and reads every recording into samples of side x side frames. Prints to
// `log` (may be null) one line per recording: samples, what was skipped and why, and when the
// frames were area-averaged from a larger camera. Throws InputError on bad input and when no
// sample is left after the filtering.
LoadedSamples load_samples(const CommandOptions& o, int side, std::FILE* log);

// The network of `o` with `cells` outputs and, for conv, input `side`. Throws InputError on an
// option the network cannot take (e.g. an optimizer configuration nn::check refuses).
std::unique_ptr<fw::nn::Model> make_network(const CommandOptions& o, int cells, int side);

}  // namespace bcnav::tools::train
