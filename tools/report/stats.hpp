// Small statistics the figures share: a trailing moving average that skips NaN gaps and a
// percentile (to scale an axis without one outlier flattening the rest). Measurements of runs
// (distance, MSE, contacts) are the analysis library's (analysis/metrics.hpp, results.hpp).
#pragma once

#include <cstddef>
#include <vector>

namespace bcnav::tools::report {

// Mean of the last `window` finite values at each index (NaN until one is seen).
std::vector<double> moving_average(const std::vector<double>& v, std::size_t window);
// The q-quantile (0..1) of the finite values; 0 when there are none.
double percentile(std::vector<double> v, double q);

}  // namespace bcnav::tools::report
