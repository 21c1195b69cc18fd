// The experiment's results as the page shows them: the analysis library's results.json and
// results.md in the experiment folder (computed from the runs and written when either is
// missing), with their per-variant and per-(variant, seed, test world) numbers read back, so
// the page's chart and table show exactly what results.md says.
#pragma once

#include <string>
#include <vector>

#include "tools/analysis/manifest.hpp"
#include "tools/analysis/results.hpp"

namespace bcnav::tools::report {

struct ResultTables {
  std::vector<analysis::GroupResult> variants;  // per variant over all seeds and test worlds
  std::vector<analysis::GroupResult> groups;    // per (variant, seed, test world)
  bool computed = false;  // results.json or .md was missing: computed and written just now
};

// When DIR/results.json or DIR/results.md is missing, analysis::compute_results +
// write_results; then the groups and variants (from memory when just computed, else from
// results.json). Throws std::runtime_error naming the file when results.json cannot be read.
ResultTables load_or_compute_results(const analysis::Manifest& m, const std::string& dir);

// The "groups" and "variants" of a results.json, read by analysis::read_results (the reader
// of what analysis::write_results writes: every field present, non-finite numbers as
// results.hpp says); std::runtime_error naming the file and what is wrong otherwise.
ResultTables read_result_tables(const std::string& results_json);

}  // namespace bcnav::tools::report
