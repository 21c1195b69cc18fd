// bcnav-report DIR: figures and an HTML page for an experiment folder written by
// bcnav-experiment. Prints the page's path; exits 1 with the reason on bad input.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "tools/report/report.hpp"

int main(int argc, char** argv) {
  using namespace bcnav::tools::report;
  CLI::App app{"bcnav-report: figures (PNG) and an HTML page for a bcnav-experiment folder"};
  std::string dir;
  ReportOptions options;
  app.add_option("dir", dir, "experiment folder (holds experiment.json)")->required();
  app.add_option("--camera-frames", options.camera_frames, "camera snapshots per test world")
      ->check(CLI::Range(0, 12));
  app.add_option("--grid-cells", options.grid_cells, "grid cells shown for g24 (0..23)")
      ->check(CLI::Range(0, 23));
  CLI11_PARSE(app, argc, argv);
  try {
    const ReportOutput out = write_report(dir, options);
    for (const auto& n : out.notes) std::fprintf(stderr, "bcnav-report: note: %s\n", n.c_str());
    std::printf("%s\n", out.html_path.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bcnav-report: %s\n", e.what());
    return 1;
  }
}
