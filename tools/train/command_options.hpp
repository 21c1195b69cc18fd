// bcnav-train's command line: `bcnav-train [options] INPUT...` trains, `bcnav-train eval
// --weights W [options] INPUT...` scores a frozen network. Both take the same data, label and
// network options, so an evaluation builds its samples and its network exactly as the training
// did. Parsing only: what the options mean is done by train_command.cpp.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "firmware_like/learn/augment.hpp"
#include "firmware_like/nn/model.hpp"
#include "tools/train/inputs.hpp"
#include "tools/train/recording_samples.hpp"

namespace bcnav::tools::train {

struct CommandOptions {
  bool eval = false;
  std::vector<std::string> inputs;
  InputOptions input{};
  SampleOptions samples{};
  std::string cells = "b8";
  fw::nn::Shape net = fw::nn::Shape::kConv;
  fw::nn::ModelOptions model{};  // conv_input, optimizer, loss, seed, threads
  bool net_input_given = false;  // eval: the weights file's input size unless --net-input
  int epochs = 10;
  int batch = 32;
  fw::learn::AugmentConfig augment{};
  std::uint64_t seed = 1;
  std::vector<std::string> val_worlds;
  double val_fraction = 0.0;
  std::string out_dir = "out/train";
  bool progress = true;
  // eval
  std::string weights;
  std::string json_path;
  std::string means_from;  // a training summary.json: its training-label means
  std::vector<std::string> command_line;
};

// Parses argv (argv[1] == "eval" selects the evaluation). Returns false when the program should
// end at once with exit_code: 0 after --help (printed on `out`), 2 after a bad option (the
// message printed on `err`).
bool parse_command(int argc, char** argv, CommandOptions& o, int& exit_code, std::FILE* out,
                   std::FILE* err);

}  // namespace bcnav::tools::train
