#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "tools/report/figures/figures.hpp"
#include "tools/report/plot/axes.hpp"
#include "tools/report/stats.hpp"

namespace bcnav::tools::report::figures {

namespace {
// Short marker label for a run: "c2 w3" (cycle, index of its world in the protocol).
std::string run_label(const analysis::RunEntry& r, const std::vector<std::string>& worlds) {
  std::string w = r.world;
  for (std::size_t i = 0; i < worlds.size(); ++i) {
    if (worlds[i] == r.world_path || worlds[i] == r.world) w = "w" + std::to_string(i + 1);
  }
  return "c" + std::to_string(r.cycle) + " " + w;
}
}  // namespace

cv::Mat3b training_loss(const std::vector<TrainingRun>& runs, const std::string& title,
                        const std::vector<std::string>& train_worlds) {
  std::vector<double> xs, ys, untrained;
  struct Mark {
    double x;
    std::string label;
    bool new_cycle;
  };
  std::vector<Mark> marks;
  int prev_cycle = -1;
  bool frame_fallback = false;
  for (const auto& tr : runs) {
    marks.push_back({static_cast<double>(xs.size()), run_label(*tr.run, train_worlds),
                     tr.run->cycle != prev_cycle});
    prev_cycle = tr.run->cycle;
    if (!tr.track->training.empty()) {
      for (const auto& s : tr.track->training) {
        xs.push_back(static_cast<double>(xs.size()));
        ys.push_back(s.loss);
        untrained.push_back(s.untrained_loss > 0 ? s.untrained_loss : NAN);
      }
    } else {
      // No event log: the per-frame loss of the recording is the same quantity before the
      // update, for the frames that were trained on.
      frame_fallback = frame_fallback || !tr.track->frames.empty();
      for (const auto& f : tr.track->frames) {
        xs.push_back(static_cast<double>(xs.size()));
        ys.push_back(f.loss);
        untrained.push_back(NAN);
      }
    }
  }
  const int w = 1400, h = 520;
  cv::Mat3b img = plot::blank(w, h);
  const double ymax = std::max(1e-3, percentile(ys, 0.995) * 1.1);
  plot::Axes ax(img, {0, 0, w, h}, {0, std::max<double>(1, static_cast<double>(xs.size()))},
                {0, ymax});
  const std::size_t window = std::clamp<std::size_t>(xs.size() / 60, 5, 200);
  std::vector<plot::LegendEntry> legend;
  ax.line(xs, ys, {235, 206, 160}, 1);  // faint: every sample
  legend.push_back({"loss per sample", {235, 206, 160}});
  ax.line(xs, moving_average(ys, window), plot::kBlue, 2);
  legend.push_back({"moving average (" + std::to_string(window) + " samples)", plot::kBlue});
  if (std::any_of(untrained.begin(), untrained.end(), [](double v) { return std::isfinite(v); })) {
    ax.line(xs, moving_average(untrained, window), plot::kOrange, 2);
    legend.push_back({"untrained network (moving average)", plot::kOrange});
  }
  for (const auto& m : marks) {
    ax.vline(m.x, m.new_cycle ? plot::kRed : plot::kGrey, m.label);
  }
  ax.hline(0.02, plot::kGreen, "0.02 (paper)");
  ax.hline(0.05, plot::kGreen, "0.05 (paper)");
  ax.frame();
  ax.xlabel(frame_fallback ? "frame (training runs in order; per-frame loss from the recording)"
                           : "training sample (training runs in order)");
  ax.ylabel("MSE loss before the update");
  ax.legend(legend);
  std::string key;
  for (std::size_t i = 0; i < train_worlds.size(); ++i) {
    key += (i ? ", w" : "w") + std::to_string(i + 1) + " = " + train_worlds[i];
  }
  if (xs.empty()) key = "no training samples in these runs";
  return plot::with_title(img, title, key + "   (red lines: a new cycle)");
}

}  // namespace bcnav::tools::report::figures
