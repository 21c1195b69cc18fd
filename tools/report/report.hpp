// bcnav-report's work: read an experiment folder (experiment.json, the runs' recordings and
// event logs), draw the figures into DIR/report/ and write DIR/report/index.html that shows
// them. The page's numbers (per-variant chart and table, the embedded results.md) are the
// analysis library's results: DIR/results.json and DIR/results.md, computed from the runs and
// written first when either is missing.
#pragma once

#include <string>
#include <vector>

namespace bcnav::tools::report {

struct ReportOptions {
  int camera_frames = 4;                  // snapshots per test world
  std::vector<int> grid_cells{0, 8, 16};  // grid cells shown for the g24 variant
};

struct ReportOutput {
  std::string html_path;
  std::vector<std::string> figures;  // PNG paths written
  std::vector<std::string> notes;    // runs skipped and why, figures not drawn and why
};

// Throws std::runtime_error naming the file when experiment.json, a finished run's recording or
// an existing results.json is missing or unreadable, or when an output cannot be written.
ReportOutput write_report(const std::string& experiment_dir, const ReportOptions& options = {});

}  // namespace bcnav::tools::report
