// Reading one of the experiment's JSON files (experiment.json, results.json) into its struct:
// an error names the file and what was wrong, whether it cannot be opened, is not JSON, or
// does not hold what `T` needs.
#pragma once

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace bcnav::tools::analysis {

// `what`: the file's contents for the messages, e.g. "experiment manifest" ("path: cannot open
// the experiment manifest", "path: not a valid experiment manifest: <reason>").
template <class T>
T read_json_file(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the " + what);
  try {
    return nlohmann::json::parse(in).get<T>();
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": not a valid " + what + ": " + e.what());
  }
}

}  // namespace bcnav::tools::analysis
