// What bcnav-train reads: each INPUT is an MCAP recording or an experiment folder (it holds
// experiment.json). A folder stands for the recordings of its finished runs of the chosen
// phases (training runs by default), each with the world the manifest names; a recording
// given directly is in the world --world-of names for it, else the world is its file name
// without the extension.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace bcnav::tools::train {

struct InputOptions {
  std::vector<std::string> phases{"train"};  // "train", "test"
  std::vector<std::string> variants;         // experiment runs of these variants only; empty: all
  std::vector<std::pair<std::string, std::string>> world_of;  // recording path -> world name
};

struct RecordingInput {
  std::string path;   // the MCAP file
  std::string world;  // the world its samples belong to
  std::string run;    // the manifest's run id; "" for a file given directly
  std::string phase;  // the run's phase; "" for a file given directly
};

// Throws InputError: no inputs, a missing path, a folder without a readable experiment.json, a
// folder with no finished run of the phases asked for, an unknown phase, a --world-of entry
// that names no input recording. `notes` gets what was left out and why (runs not done).
std::vector<RecordingInput> resolve_inputs(const std::vector<std::string>& inputs,
                                           const InputOptions& options,
                                           std::vector<std::string>& notes);

// "FILE=NAME" -> {FILE, NAME}; throws InputError when there is no '=' or a side is empty.
std::pair<std::string, std::string> parse_world_of(const std::string& text);

}  // namespace bcnav::tools::train
