// Small formatting helpers shared by the printers of bcnav-bench nn (report.cpp for the paper
// network and the machine, conv_report.cpp for the ConvNet): numbers, percentages, ratios of
// two timings and the JSON pieces.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

#include "tools/bench/nn/results.hpp"

namespace bcnav::tools::bench::fmt {

inline std::string pct(double x) {
  if (!(x > 0) || !std::isfinite(x)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.1f%%", 100 * x);
  return b;
}

inline std::string fixed(double x, int digits) {
  if (!std::isfinite(x)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, x);
  return b;
}

// slow / fast as "2.50x", or "-" when either is missing.
inline std::string ratio(double slow_ms, double fast_ms) {
  if (!(slow_ms > 0) || !(fast_ms > 0)) return "-";
  return fixed(slow_ms / fast_ms, 2) + "x";
}
inline std::string ratio(const Timing& slow, const Timing& fast) {
  if (!slow.measured || !fast.measured) return "-";
  return ratio(slow.median_ms, fast.median_ms);
}

inline void json_timing(std::FILE* f, const char* key, const Timing& t, bool comma) {
  if (!t.measured) {
    std::fprintf(f, "\"%s\": null%s", key, comma ? ", " : "");
    return;
  }
  std::fprintf(f,
               "\"%s\": {\"median_ms\": %.6f, \"min_ms\": %.6f, \"max_ms\": %.6f, \"reps\": %d}%s",
               key, t.median_ms, t.min_ms, t.max_ms, t.reps, comma ? ", " : "");
}

inline std::string json_str(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (c == '\n') {
      o += "\\n";
    } else if (static_cast<unsigned char>(c) < 0x20) {
      o += ' ';
    } else {
      o += c;
    }
  }
  return o + "\"";
}

// "OpenBLAS", "reference BLAS" or the path, from the libblas.so.3 a peer really mapped.
inline std::string blas_kind(const std::string& path) {
  if (path.find("openblas") != std::string::npos) return "OpenBLAS";
  if (path.find("/blas/") != std::string::npos) return "reference BLAS";
  return path;
}

inline std::string malloc_kind(const std::string& malloc) {
  return malloc.find("jemalloc") != std::string::npos ? "jemalloc" : malloc;
}

}  // namespace bcnav::tools::bench::fmt
