// INPUT paths -> recordings with worlds, through experiment manifests (inputs.hpp).
#include "tools/train/inputs.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "tools/analysis/manifest.hpp"
#include "tools/train/input_error.hpp"

namespace bcnav::tools::train {
namespace {

namespace fs = std::filesystem;

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ea, eb;
  const fs::path ca = fs::weakly_canonical(a, ea), cb = fs::weakly_canonical(b, eb);
  if (ea || eb) return a == b;
  return ca == cb;
}

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

void add_folder(const std::string& dir, const InputOptions& options,
                std::vector<RecordingInput>& out, std::vector<std::string>& notes) {
  const std::string manifest_path = (fs::path(dir) / "experiment.json").string();
  if (!fs::exists(manifest_path)) {
    throw InputError(dir +
                     ": a folder without experiment.json (give an experiment folder or an "
                     "MCAP recording)");
  }
  analysis::Manifest manifest;
  try {
    manifest = analysis::read_manifest(manifest_path);
  } catch (const std::exception& e) {
    throw InputError(e.what());
  }
  std::size_t added = 0;
  std::map<std::string, int> not_done;  // status -> runs
  for (const analysis::RunEntry& run : manifest.runs) {
    if (!contains(options.phases, run.phase)) continue;
    if (!options.variants.empty() && !contains(options.variants, run.variant)) continue;
    if (run.status != "done" || run.recording.empty()) {
      ++not_done[run.status + (run.recording.empty() ? ", no recording" : "")];
      continue;
    }
    RecordingInput in;
    in.path = (fs::path(dir) / run.recording).string();
    in.world = run.world.empty() ? run.world_path : run.world;
    in.run = run.id;
    in.phase = run.phase;
    out.push_back(std::move(in));
    ++added;
  }
  for (const auto& [status, n] : not_done) {
    notes.push_back(dir + ": left out " + std::to_string(n) + " run(s) of phase " +
                    joined(options.phases) + " with status " + status);
  }
  if (added == 0) {
    throw InputError(dir + ": no finished run of phase " + joined(options.phases) +
                     (options.variants.empty() ? "" : " and variant " + joined(options.variants)) +
                     " with a recording (" + std::to_string(manifest.runs.size()) +
                     " runs in experiment.json)");
  }
}

}  // namespace

std::pair<std::string, std::string> parse_world_of(const std::string& text) {
  const auto eq = text.rfind('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    throw InputError("--world-of " + text + ": expected FILE=NAME");
  }
  return {text.substr(0, eq), text.substr(eq + 1)};
}

std::vector<RecordingInput> resolve_inputs(const std::vector<std::string>& inputs,
                                           const InputOptions& options,
                                           std::vector<std::string>& notes) {
  if (inputs.empty()) throw InputError("no INPUT: give MCAP recordings or experiment folders");
  if (options.phases.empty()) throw InputError("--phases: empty (train, test or train,test)");
  for (const auto& p : options.phases) {
    if (p != "train" && p != "test") {
      throw InputError("--phases: unknown phase '" + p + "' (train, test)");
    }
  }
  std::vector<RecordingInput> out;
  for (const std::string& input : inputs) {
    if (!fs::exists(input)) throw InputError(input + ": no such file or folder");
    if (fs::is_directory(input)) {
      add_folder(input, options, out, notes);
      continue;
    }
    RecordingInput in;
    in.path = input;
    in.world = fs::path(input).stem().string();
    out.push_back(std::move(in));
  }
  for (const auto& [file, world] : options.world_of) {
    bool used = false;
    for (RecordingInput& in : out) {
      if (same_file(in.path, file)) {
        in.world = world;
        used = true;
      }
    }
    if (!used)
      throw InputError("--world-of " + file + "=" + world + ": " + file +
                       " is not one of the input recordings");
  }
  return out;
}

}  // namespace bcnav::tools::train
