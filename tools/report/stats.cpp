#include "tools/report/stats.hpp"

#include <algorithm>
#include <cmath>
#include <deque>

namespace bcnav::tools::report {

std::vector<double> moving_average(const std::vector<double>& v, std::size_t window) {
  std::vector<double> out(v.size(), NAN);
  std::deque<double> win;
  double sum = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (std::isfinite(v[i])) {
      win.push_back(v[i]);
      sum += v[i];
      if (win.size() > std::max<std::size_t>(window, 1)) {
        sum -= win.front();
        win.pop_front();
      }
    }
    if (!win.empty()) out[i] = sum / static_cast<double>(win.size());
  }
  return out;
}

double percentile(std::vector<double> v, double q) {
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  if (v.empty()) return 0;
  const auto k =
      static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

}  // namespace bcnav::tools::report
