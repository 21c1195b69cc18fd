// bcnav-train's two commands (train_run.cpp, eval_run.cpp) and the whole program as a function
// (command.cpp), so the tests run it in-process: parse, run, map errors to exit codes.
//   0  done
//   1  an unexpected failure (a file that cannot be written, a bug)
//   2  bad input: options, recordings, experiment folders, weights (the message says which)
#pragma once

#include <cstdio>

#include "tools/train/command_options.hpp"

namespace bcnav::tools::train {

// Trains and writes weights.bcnw, best.bcnw, summary.json and curve.png into o.out_dir. One
// line per epoch on `out`; the progress bar and the data notes on `err`. Throws InputError on
// bad input.
int run_train(const CommandOptions& o, std::FILE* out, std::FILE* err);

// Scores o.weights on the samples of the INPUTs: a table on `out` and, with o.json_path, the
// same as JSON. Throws InputError on bad input.
int run_eval(const CommandOptions& o, std::FILE* out, std::FILE* err);

// The program: `bcnav-train ...` or `bcnav-train eval ...`; returns the exit code.
int train_main(int argc, char** argv, std::FILE* out, std::FILE* err);

}  // namespace bcnav::tools::train
