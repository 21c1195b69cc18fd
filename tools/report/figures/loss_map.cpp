#include <algorithm>
#include <cstdio>

#include "tools/report/figures/figures.hpp"
#include "tools/report/figures/map_panel.hpp"
#include "tools/report/plot/canvas.hpp"
#include "tools/report/stats.hpp"

namespace bcnav::tools::report::figures {

cv::Mat3b loss_map(const sim::World& world, const analysis::Track& track,
                   const std::string& title) {
  const MapCanvas canvas(world, 520);
  std::vector<MapPoint> pts;
  std::vector<double> losses;
  for (const auto& f : track.frames) {
    pts.push_back({f.x_m, f.y_m, f.loss});
    losses.push_back(f.loss);
  }
  // Scale to the 99th percentile: one crash frame should not turn the rest dark.
  const double hi = std::max(1e-3, percentile(losses, 0.99));
  double mean = 0;
  for (double l : losses) mean += l;
  if (!losses.empty()) mean /= static_cast<double>(losses.size());
  char sub[160];
  std::snprintf(sub, sizeof sub, "%zu frames, mean MSE %.4f; colour clipped at the 99th percentile",
                losses.size(), mean);
  return plot::with_title(canvas.panel(pts, 0.0, hi, "MSE per frame", "MSE"), title, sub);
}

}  // namespace bcnav::tools::report::figures
