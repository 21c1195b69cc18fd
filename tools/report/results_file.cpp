#include "tools/report/results_file.hpp"

#include <filesystem>
#include <utility>

namespace bcnav::tools::report {

namespace fs = std::filesystem;

ResultTables read_result_tables(const std::string& results_json) {
  analysis::Results r = analysis::read_results(results_json);
  return {std::move(r.variants), std::move(r.groups), false};
}

ResultTables load_or_compute_results(const analysis::Manifest& m, const std::string& dir) {
  const fs::path json_path = fs::path(dir) / "results.json";
  if (fs::exists(json_path) && fs::exists(fs::path(dir) / "results.md")) {
    return read_result_tables(json_path.string());
  }
  analysis::Results r = analysis::compute_results(m, dir);
  analysis::write_results(r, dir);
  return {std::move(r.variants), std::move(r.groups), true};
}

}  // namespace bcnav::tools::report
