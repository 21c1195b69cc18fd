#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "tools/report/figures/figures.hpp"
#include "tools/report/plot/axes.hpp"

namespace bcnav::tools::report::figures {

namespace {

struct Series {
  std::string label;  // legend entry; empty for a single series
  cv::Scalar colour;
  std::vector<double> values;      // one per variant; NaN: not measured (no bar, "n/a")
  std::vector<std::string> texts;  // written above each bar
};

// Bars per variant (one per series, side by side), each labelled with its text; values that are
// not finite get no bar and their text (e.g. "n/a", "inf") at the bottom in grey.
cv::Mat3b bar_panel(const std::vector<std::string>& names, const std::vector<Series>& series,
                    int slot_px, double y_max, const std::string& title,
                    const std::string& ylabel) {
  const int n = static_cast<int>(names.size());
  const int w = std::max(360, slot_px * n + 120), h = 380;
  double hi = y_max;
  if (hi <= 0) {
    for (const auto& s : series) {
      for (double x : s.values) {
        if (std::isfinite(x)) hi = std::max(hi, x);
      }
    }
    // Headroom for the value labels and, with several series, the legend.
    hi = hi > 0 ? hi * (series.size() > 1 ? 1.45 : 1.15) : 1;
  }
  cv::Mat3b img = plot::blank(w, h);
  plot::Axes ax(img, {0, 0, w, h}, {-0.6, static_cast<double>(n) - 0.4}, {0, hi});
  const double group = 0.75, width = group / static_cast<double>(series.size());
  const double font = series.size() > 1 ? 0.35 : 0.4;
  const auto x_of = [&](std::size_t k, std::size_t i) {
    return static_cast<double>(i) - group / 2 + width * (static_cast<double>(k) + 0.5);
  };
  for (std::size_t k = 0; k < series.size(); ++k) {
    for (std::size_t i = 0; i < series[k].values.size(); ++i) {
      const double v = series[k].values[i];
      if (std::isfinite(v)) ax.bar(x_of(k, i), v, width * 0.9, series[k].colour);
    }
  }
  ax.x_categories(names);
  ax.frame();
  // The values, over the grid lines: a zero bar (no contacts) is otherwise invisible.
  for (std::size_t k = 0; k < series.size(); ++k) {
    for (std::size_t i = 0; i < series[k].values.size(); ++i) {
      const double v = series[k].values[i];
      const bool bar = std::isfinite(v);
      plot::text(img, series[k].texts[i], ax.to_px(x_of(k, i), bar ? v : 0) + cv::Point(0, -6),
                 plot::Align::kCentre, {font, 1, bar ? plot::kBlack : plot::kGrey});
    }
  }
  if (series.size() > 1) {
    std::vector<plot::LegendEntry> legend;
    for (const auto& s : series) legend.push_back({s.label, s.colour});
    ax.legend(legend);
  }
  ax.title(title);
  ax.xlabel("variant (test episodes)");
  ax.ylabel(ylabel);
  return img;
}

std::string num(double v, int decimals) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

}  // namespace

cv::Mat3b variant_bars(const std::vector<analysis::GroupResult>& variants,
                       const std::string& title) {
  const double nan = std::nan("");
  std::vector<std::string> names;
  Series contacts{"", plot::kOrange, {}, {}};
  Series mse{"all cells", plot::kBlue, {}, {}};
  Series front{"front cells", plot::kGreen, {}, {}};
  Series baseline{"per-cell mean (baseline)", plot::kGrey, {}, {}};
  Series collision_free{"", plot::kGreen, {}, {}};
  for (const auto& g : variants) {
    names.push_back(g.variant + " (" + std::to_string(g.episodes) + ")");
    // +inf: contacts with no distance driven (the results' convention).
    const bool finite_rate = std::isfinite(g.contacts_per_100m);
    contacts.values.push_back(finite_rate ? g.contacts_per_100m : nan);
    contacts.texts.push_back(finite_rate ? num(g.contacts_per_100m, 2) : "inf");
    // The analysis leaves MSEs at 0 when there were no frames: not measured, not perfect.
    const bool frames = g.frames > 0;
    for (auto [s, v] : {std::pair{&mse, g.mse}, std::pair{&front, g.front_mse},
                        std::pair{&baseline, g.baseline_mean_mse}}) {
      s->values.push_back(frames ? v : nan);
      s->texts.push_back(frames && std::isfinite(v) ? num(v, 4) : "n/a");
    }
    const bool episodes = g.episodes > 0;
    collision_free.values.push_back(episodes ? g.collision_free_fraction : nan);
    collision_free.texts.push_back(episodes ? num(g.collision_free_fraction, 2) + " (" +
                                                  std::to_string(g.collision_free) + "/" +
                                                  std::to_string(g.episodes) + ")"
                                            : "n/a");
  }
  const std::vector<cv::Mat3b> panels{
      bar_panel(names, {contacts}, 90, 0, "contacts per 100 m driven", "contacts / 100 m"),
      bar_panel(names, {mse, front, baseline}, 170, 0, "MSE per frame", "MSE"),
      bar_panel(names, {collision_free}, 90, 1.15, "collision-free episodes",
                "fraction of episodes")};
  return plot::with_title(plot::hstack(panels, 20), title,
                          "from results.json (all seeds and test worlds of each variant)");
}

}  // namespace bcnav::tools::report::figures
