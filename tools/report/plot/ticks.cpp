#include "tools/report/plot/ticks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace bcnav::tools::report::plot {

namespace {
double nice_step(double lo, double hi, int target) {
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  const double nice = f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0;
  return nice * mag;
}
}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> out;
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo)) return out;
  const double step = nice_step(lo, hi, target);
  const double eps = step * 1e-9;
  for (double t = std::ceil((lo - eps) / step) * step; t <= hi + eps; t += step) {
    out.push_back(std::abs(t) < eps ? 0.0 : t);  // no "-0"
    if (out.size() > 100) break;                 // a range of huge dynamic, never hang
  }
  return out;
}

std::string format_tick(double v, double lo, double hi, int target) {
  int decimals = 0;
  if (hi > lo && std::isfinite(hi - lo)) {
    const double step = nice_step(lo, hi, target);
    decimals = std::clamp(static_cast<int>(-std::floor(std::log10(step) + 1e-9)), 0, 6);
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace bcnav::tools::report::plot
