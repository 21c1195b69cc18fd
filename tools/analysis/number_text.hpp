// How the results print a number - in the paper's claims' evidence, the targets, results.md
// and the terminal table alike: fixed point with `prec` decimals, and "inf", "-inf" or "nan"
// for a value that is not finite.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

namespace bcnav::tools::analysis {

inline std::string fmt(double v, int prec = 3) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", prec, v);
  return buf;
}

}  // namespace bcnav::tools::analysis
