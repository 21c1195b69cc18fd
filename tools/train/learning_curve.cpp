// curve.png, drawn with bcnav-report's plotting module (learning_curve.hpp).
#include "tools/train/learning_curve.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "tools/report/plot/axes.hpp"
#include "tools/report/plot/canvas.hpp"

namespace bcnav::tools::train {

namespace plot = report::plot;

void write_learning_curve(const std::string& path, const std::vector<CurvePoint>& points,
                          double baseline_front_mse, const std::string& title) {
  std::vector<double> xs, train, val, all;
  for (const CurvePoint& p : points) {
    xs.push_back(p.epoch);
    train.push_back(p.train_loss);
    val.push_back(p.val_front_mse);
  }
  all = train;
  all.insert(all.end(), val.begin(), val.end());
  all.push_back(baseline_front_mse);
  all.push_back(0.0);  // MSEs: the axis starts at 0
  const int w = 900, h = 480;
  cv::Mat3b img = plot::blank(w, h);
  const double last = xs.empty() ? 1.0 : std::max(1.0, xs.back());
  plot::Axes ax(img, {0, 0, w, h}, {0.5, last + 0.5}, plot::data_range(all, 0.05));
  std::vector<plot::LegendEntry> legend;
  ax.line(xs, train, plot::kBlue, 2);
  ax.points(xs, train, plot::kBlue, 3);
  legend.push_back({"training loss (mean batch MSE before each update)", plot::kBlue});
  const bool have_val =
      std::any_of(val.begin(), val.end(), [](double v) { return std::isfinite(v); });
  if (have_val) {
    ax.line(xs, val, plot::kOrange, 2);
    ax.points(xs, val, plot::kOrange, 3);
    legend.push_back({"validation front-cell MSE", plot::kOrange});
  }
  if (std::isfinite(baseline_front_mse)) {
    ax.hline(baseline_front_mse, plot::kGrey);
    legend.push_back(
        {"per-cell-mean predictor (training means), validation front-cell MSE", plot::kGrey});
  }
  ax.frame();
  ax.xlabel("epoch");
  ax.ylabel("MSE");
  ax.legend(legend);
  const cv::Mat3b out =
      plot::with_title(img, title, have_val ? "" : "no validation worlds: training loss only");
  if (out.empty() || !cv::imwrite(path, out)) throw std::runtime_error(path + ": cannot write PNG");
}

}  // namespace bcnav::tools::train
