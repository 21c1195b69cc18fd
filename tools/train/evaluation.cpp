// Predictions and the validation measures (evaluation.hpp).
#include "tools/train/evaluation.hpp"

#include <cmath>
#include <stdexcept>

#include "tools/analysis/metrics.hpp"

namespace bcnav::tools::train {

std::vector<float> predict(fw::nn::Model& model, const SampleSet& set,
                           std::span<const int> indices) {
  const auto cells = static_cast<std::size_t>(set.cells());
  if (model.input_size() != set.frame_bytes() || model.outputs() != set.cells()) {
    throw std::invalid_argument("predict: the network takes " + std::to_string(model.input_size()) +
                                " bytes and gives " + std::to_string(model.outputs()) +
                                " outputs; the samples have " + std::to_string(set.frame_bytes()) +
                                " bytes and " + std::to_string(cells) + " labels");
  }
  std::vector<float> out(indices.size() * cells);
  for (std::size_t k = 0; k < indices.size(); ++k) {
    model.forward(set.frame(static_cast<std::size_t>(indices[k])),
                  std::span(out).subspan(k * cells, cells));
  }
  return out;
}

std::vector<float> label_means(const SampleSet& set, std::span<const int> indices) {
  const auto cells = static_cast<std::size_t>(set.cells());
  std::vector<double> sum(cells, 0.0);
  for (const int i : indices) {
    const auto l = set.labels(static_cast<std::size_t>(i));
    for (std::size_t c = 0; c < cells; ++c) sum[c] += l[c];
  }
  std::vector<float> means(cells, std::nanf(""));
  if (indices.empty()) return means;
  for (std::size_t c = 0; c < cells; ++c) {
    means[c] = static_cast<float>(sum[c] / static_cast<double>(indices.size()));
  }
  return means;
}

PredictionMetrics score(const SampleSet& set, std::span<const int> indices,
                        std::span<const float> predictions, std::span<const float> means,
                        const std::string& cells_name) {
  const auto cells = static_cast<std::size_t>(set.cells());
  if (predictions.size() != indices.size() * cells || (!means.empty() && means.size() != cells)) {
    throw std::invalid_argument("score: " + std::to_string(predictions.size()) +
                                " predictions and " + std::to_string(means.size()) + " means for " +
                                std::to_string(indices.size()) + " samples of " +
                                std::to_string(cells) + " cells");
  }
  PredictionMetrics m;
  m.frames = static_cast<int>(indices.size());
  const analysis::BlockedAheadRule rule = analysis::blocked_ahead_rule("clearance", cells_name);
  m.blocked_rule = analysis::blocked_ahead_rule_name(rule);
  if (indices.empty()) return m;
  const std::vector<int> front = analysis::front_cells(set.cells(), 45.0);
  double all = 0.0, front_sum = 0.0, cell0 = 0.0, baseline = 0.0;
  std::vector<analysis::FrameSample> frames;
  if (rule != analysis::BlockedAheadRule::kNone) frames.reserve(indices.size());
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const auto target = set.labels(static_cast<std::size_t>(indices[k]));
    const auto predicted = predictions.subspan(k * cells, cells);
    double frame = 0.0, frame_baseline = 0.0;
    for (std::size_t c = 0; c < cells; ++c) {
      const double e = static_cast<double>(predicted[c]) - target[c];
      frame += e * e;
      if (!means.empty()) {
        const double b = static_cast<double>(means[c]) - target[c];
        frame_baseline += b * b;
      }
    }
    all += frame / static_cast<double>(cells);
    baseline += frame_baseline / static_cast<double>(cells);
    for (const int c : front) {
      const double e = static_cast<double>(predicted[static_cast<std::size_t>(c)]) -
                       target[static_cast<std::size_t>(c)];
      front_sum += e * e;
    }
    const double e0 = static_cast<double>(predicted[0]) - target[0];
    cell0 += e0 * e0;
    if (rule != analysis::BlockedAheadRule::kNone) {
      analysis::FrameSample f;
      f.count = set.cells();
      std::copy(predicted.begin(), predicted.end(), f.predicted.begin());
      std::copy(target.begin(), target.end(), f.target.begin());
      frames.push_back(f);
    }
  }
  const auto n = static_cast<double>(indices.size());
  m.mse = all / n;
  m.front_mse = front.empty() ? std::nan("") : front_sum / (n * static_cast<double>(front.size()));
  m.cell0_mse = cell0 / n;
  if (!means.empty()) m.mean_baseline_mse = baseline / n;
  if (rule != analysis::BlockedAheadRule::kNone) {
    m.blocked = analysis::count_blocked_ahead(rule, frames);
    m.blocked_rates = analysis::blocked_ahead_rates(m.blocked);
  }
  return m;
}

}  // namespace bcnav::tools::train
