// Sliding-window statistics of sample arrivals for `bcnav-topic hz` and `bw`: the last N
// (receive time, size) pairs, rate and period/size mean, min, max and standard deviation.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <deque>

namespace bcnav::tools::topic {

struct Summary {
  std::size_t samples = 0;
  double rate_hz = 0;  // (samples - 1) / span of their receive times
  double period_mean_s = 0, period_min_s = 0, period_max_s = 0, period_stddev_s = 0;
  double bytes_per_s = 0;  // bytes of all but the first sample over the span
  double size_mean = 0, size_min = 0, size_max = 0;
};

class WindowStats {
 public:
  explicit WindowStats(std::size_t window) : window_(std::max<std::size_t>(window, 2)) {}

  void add(double receive_time_s, std::size_t bytes) {
    arrivals_.push_back({receive_time_s, bytes});
    while (arrivals_.size() > window_) arrivals_.pop_front();
  }

  Summary summary() const {
    Summary s;
    s.samples = arrivals_.size();
    if (arrivals_.empty()) return s;
    double size_sum = 0;
    s.size_min = s.size_max = static_cast<double>(arrivals_.front().bytes);
    for (const auto& a : arrivals_) {
      const double b = static_cast<double>(a.bytes);
      size_sum += b;
      s.size_min = std::min(s.size_min, b);
      s.size_max = std::max(s.size_max, b);
    }
    s.size_mean = size_sum / static_cast<double>(arrivals_.size());
    if (arrivals_.size() < 2) return s;
    const double span = arrivals_.back().t - arrivals_.front().t;
    const double n = static_cast<double>(arrivals_.size() - 1);
    if (span > 0) {
      s.rate_hz = n / span;
      s.bytes_per_s = (size_sum - static_cast<double>(arrivals_.front().bytes)) / span;
    }
    s.period_mean_s = span / n;
    s.period_min_s = 1e300;
    s.period_max_s = 0;
    double var = 0;
    for (std::size_t i = 1; i < arrivals_.size(); ++i) {
      const double p = arrivals_[i].t - arrivals_[i - 1].t;
      s.period_min_s = std::min(s.period_min_s, p);
      s.period_max_s = std::max(s.period_max_s, p);
      var += (p - s.period_mean_s) * (p - s.period_mean_s);
    }
    s.period_stddev_s = std::sqrt(var / n);
    return s;
  }

 private:
  struct Arrival {
    double t;
    std::size_t bytes;
  };
  std::size_t window_;
  std::deque<Arrival> arrivals_;
};

}  // namespace bcnav::tools::topic
