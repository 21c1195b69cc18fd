// Where axis ticks go and how they are written: "nice" steps (1, 2, 5 x 10^k) so a reader can
// interpolate, and labels with just enough decimals for the step.
#pragma once

#include <string>
#include <vector>

namespace bcnav::tools::report::plot {

// Ticks inside [lo, hi], about `target` of them, at multiples of a nice step. Empty when the
// range is empty or not finite.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);
// `v` with as many decimals as ticks over [lo, hi] need.
std::string format_tick(double v, double lo, double hi, int target = 6);

}  // namespace bcnav::tools::report::plot
